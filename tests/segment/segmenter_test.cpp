// Segmenter::segment: each output of a request, the coarse-to-fine mask against the exact one,
// and the request's checks.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"
#include "support/small_trained_model.hpp"

namespace handseg {
namespace {

const Segmenter& default_segmenter() {
  static const Segmenter segmenter(load_default_model(), 2);
  return segmenter;
}

const SyntheticSession& scenes() {
  static const SyntheticSession s = [] {
    SceneParameters p;
    p.cols = 320;
    p.rows = 240;
    return generate_session(p, 3, 77);
  }();
  return s;
}

double f1_of(const cv::Mat& mask, const cv::Mat& truth) {
  const double tp = cv::countNonZero(mask & (truth == mask_value::skin));
  const double fp = cv::countNonZero(mask & (truth != mask_value::skin));
  const double fn = cv::countNonZero(~mask & (truth == mask_value::skin));
  return 2 * tp / (2 * tp + fp + fn);
}

TEST(Segmenter, CoarseToFineMaskDiffersFromTheExactOneOnlyInBlocksItsCornersDecided) {
  const Segmenter& s = default_segmenter();
  const int step = SegmentRequest().coarse.step;
  SegmentRequest exact_exit;
  exact_exit.coarse.exit_risk = 0.0;
  for (const SyntheticFrame& f : scenes().frames) {
    Segmenter::Workspace w;
    const cv::Mat exact = s.segment(f.frame, w, SegmentRequest().exactly());
    const cv::Mat coarse = s.segment(f.frame, w);  // with the early exit at a risk
    ASSERT_EQ(coarse.type(), CV_8UC1);
    ASSERT_EQ(cv::countNonZero((coarse != 0) & (coarse != 255)), 0) << "255 or 0";
    EXPECT_LE(cv::countNonZero(coarse != exact), coarse.total() / 100)
        << "at most 1 % of the pixels";
    EXPECT_NEAR(f1_of(coarse, f.exact_mask), f1_of(exact, f.exact_mask), 0.005)
        << "F1 within half a point";
    // With the exact early exit, a pixel that differs lies in a block whose grid corners all
    // said what it says (those it has: a block at the right or bottom edge lacks its far ones).
    const cv::Mat blocks = s.segment(f.frame, w, exact_exit);
    std::vector<cv::Point> where;
    cv::findNonZero(blocks != exact, where);
    for (const cv::Point& p : where) {
      const int x0 = p.x / step * step, y0 = p.y / step * step;
      for (const cv::Point c : {cv::Point(x0, y0), cv::Point(x0 + step, y0),
                                cv::Point(x0, y0 + step), cv::Point(x0 + step, y0 + step)}) {
        if (c.x >= blocks.cols || c.y >= blocks.rows) continue;
        EXPECT_EQ(blocks.at<std::uint8_t>(c), blocks.at<std::uint8_t>(p))
            << "pixel " << p << ", corner " << c;
      }
    }
    // Pixels without depth get no votes from a model that reads depth, on either path, unless
    // it has a no-depth forest.
    if (!s.model().no_depth) {
      EXPECT_EQ(cv::countNonZero(coarse & (f.frame.depth == 0)), 0);
    }
  }
}

// A depth model without a no-depth forest gives a pixel without depth no votes (no hand), on
// both paths; on the coarse-to-fine path such a pixel is, as a grid corner, sure of no hand.
// So a block whose four corners lack depth is no hand, whatever its other pixels would vote,
// and a block at the edge is decided by the corners it has.
TEST(Segmenter, ACornerWithoutDepthIsSureOfNoHandForADepthModelWithoutANoDepthForest) {
  const testing::SmallTrainedModel trained("coarse-corners", 31, testing::small_model_options());
  ASSERT_FALSE(trained.model.no_depth);
  const Segmenter s(trained.model, 2);
  const int step = SegmentRequest().coarse.step;
  Frame f = trained.frame;
  f.depth = trained.frame.depth.clone();
  for (int y = 0; y < f.rows(); y += step)
    for (int x = 0; x < f.cols(); x += step) f.depth.at<std::uint16_t>(y, x) = 0;
  const cv::Mat exact = s.segment(f, SegmentRequest().exactly());
  ASSERT_GT(cv::countNonZero(exact), 100) << "a test that can fail: the exact mask holds a hand";
  const cv::Mat coarse = s.segment(f);
  EXPECT_EQ(cv::countNonZero(coarse), 0) << "every block's corners lack depth";
  // With depth at the corners the coarse mask finds the hand.
  const cv::Mat whole = s.segment(trained.frame);
  EXPECT_GT(cv::countNonZero(whole), 100);
}

TEST(Segmenter, CoarseToFineWithinARoiLeavesTheRestZero) {
  const Segmenter& s = default_segmenter();
  const Frame& frame = scenes().frames[0].frame;
  const cv::Rect roi(37, 21, 150, 131);
  Segmenter::Workspace w;
  const cv::Mat coarse = s.segment(frame, w, {SegmentOutput::mask, roi});
  const cv::Mat exact = s.segment(frame, w, SegmentRequest(SegmentOutput::mask, roi).exactly());
  cv::Mat outside = coarse.clone();
  outside(roi).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  ASSERT_GT(cv::countNonZero(exact), 0) << "a test that can fail: the RoI holds hand";
  EXPECT_LE(cv::countNonZero(coarse != exact), roi.area() / 100);
}

// The coarse-to-fine mask computes the Gabor planes only where it walks, so its workspace's
// planes are not ready for prepared_votes() until prepare() makes them whole.
TEST(Segmenter, TheCoarseMasksGaborPlanesAreNotReadyForPreparedVotes) {
  const Segmenter& s = default_segmenter();
  const Frame& frame = scenes().frames[2].frame;
  Segmenter::Workspace w;
  const cv::Mat votes = s.segment(frame, w, {SegmentOutput::votes});
  EXPECT_EQ(cv::norm(s.prepared_votes(frame, w), votes, cv::NORM_INF), 0.0);
  s.segment(frame, w);
  EXPECT_THROW(s.prepared_votes(frame, w), Error);
  s.prepare(frame, w);
  EXPECT_EQ(cv::norm(s.prepared_votes(frame, w), votes, cv::NORM_INF), 0.0);
}

TEST(Segmenter, EachOutputOfARequest) {
  const Segmenter& s = default_segmenter();
  const Frame& frame = scenes().frames[1].frame;
  Segmenter::Workspace w;
  const cv::Mat votes = s.segment(frame, w, {SegmentOutput::votes});
  ASSERT_EQ(votes.type(), CV_8UC1);
  const cv::Mat p = s.segment(frame, w, {SegmentOutput::probability});
  ASSERT_EQ(p.type(), CV_32FC1);
  cv::Mat expected;
  votes.convertTo(expected, CV_32F, 1.0 / s.trees());
  EXPECT_EQ(cv::norm(p, expected, cv::NORM_INF), 0.0);
  const cv::Mat at_ten = s.segment(frame, w, SegmentRequest().with_threshold(10).exactly());
  EXPECT_EQ(cv::countNonZero(at_ten != (votes > 10)), 0);
  // The post-filter: a request's filtered votes are those of post_filtered() on its votes.
  Segmenter::Workspace fresh;
  const cv::Mat filtered = s.segment(frame, w, {SegmentOutput::filtered_votes});
  EXPECT_EQ(cv::norm(filtered, s.post_filtered(frame, fresh, votes), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(filtered, votes, cv::NORM_L1), 0.0)
      << "a test that can fail: the filter changes votes";
  EXPECT_THROW(s.segment(frame, w, {SegmentOutput::filtered_mask}), Error)
      << "the model has no post-filter threshold";
  const cv::Mat filtered_mask =
      s.segment(frame, w, SegmentRequest(SegmentOutput::filtered_mask).with_threshold(20));
  EXPECT_EQ(cv::countNonZero(filtered_mask != (filtered > 20)), 0);
}

TEST(Segmenter, PostFilterInARoiReadsTheGuideAroundIt) {
  const Segmenter& s = default_segmenter();
  const Frame& frame = scenes().frames[0].frame;
  const cv::Rect roi(40, 30, 120, 100);
  Segmenter::Workspace w, whole_guide;
  const cv::Mat votes = s.segment(frame, w, {SegmentOutput::votes, roi});
  const cv::Mat in_roi = s.segment(frame, w, {SegmentOutput::filtered_votes, roi});
  // The same votes filtered with the whole frame's guide, then cut to the RoI.
  cv::Mat expected = s.post_filtered(frame, whole_guide, votes);
  cv::Mat cut(expected.size(), CV_8U, cv::Scalar(0));
  expected(roi).copyTo(cut(roi));
  EXPECT_EQ(cv::norm(in_roi, cut, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(in_roi), 0);
}

TEST(Segmenter, BadRequestsAreRefusedByName) {
  const Segmenter& s = default_segmenter();
  const Frame& frame = scenes().frames[0].frame;
  auto message = [&](const SegmentRequest& r) {
    try {
      s.segment(frame, r);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SegmentRequest r;
  r.coarse.step = 1;
  EXPECT_NE(message(r).find("grid step is 1"), std::string::npos) << message(r);
  r.coarse.step = 17;
  EXPECT_NE(message(r).find("grid step is 17"), std::string::npos);
  r = SegmentRequest();
  r.coarse.margin = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(r).find("margin"), std::string::npos);
  r = SegmentRequest();
  r.coarse.exit_risk = 0.5;
  EXPECT_NE(message(r).find("early exit's risk is 0.5"), std::string::npos) << message(r);
  r = SegmentRequest().with_threshold(-1);
  EXPECT_NE(message(r).find("threshold -1"), std::string::npos);
  r = SegmentRequest().with_threshold(s.trees() + 1);
  EXPECT_NE(message(r).find("outside 0.."), std::string::npos);
  // An exact request needs no valid grid; a RoI outside the frame segments nothing.
  r = SegmentRequest().exactly();
  r.coarse.step = 0;
  EXPECT_EQ(message(r), "no error");
  const cv::Mat none = s.segment(frame, {SegmentOutput::probability, cv::Rect(1000, 1000, 5, 5)});
  EXPECT_EQ(none.type(), CV_32FC1);
  EXPECT_EQ(none.size(), frame.color.size());
  EXPECT_EQ(cv::countNonZero(none), 0);
}

TEST(Segmenter, MadeFromAFileOrAnInstalledNameSegmentsAsTheLoadedModel) {
  const Frame& frame = scenes().frames[0].frame;
  const std::filesystem::path realtime = installed_model_path("realtime");
  const cv::Mat expected =
      Segmenter(load_model(realtime), 2).segment(frame, {SegmentOutput::votes});
  for (const Segmenter& made :
       {Segmenter::from_file(realtime, 2), Segmenter::installed("realtime", 2)}) {
    EXPECT_EQ(made.trees(), 30);
    EXPECT_EQ(cv::countNonZero(made.segment(frame, {SegmentOutput::votes}) != expected), 0);
  }
  auto message = [](auto make) {
    try {
      make();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message([] { Segmenter::from_file("no/such.model"); });
  EXPECT_NE(missing.find("no/such.model"), std::string::npos) << missing;
  const std::string unknown = message([] { Segmenter::installed("nosuch"); });
  EXPECT_NE(unknown.find("nosuch"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("realtime"), std::string::npos) << unknown;  // the names there are
}

}  // namespace
}  // namespace handseg
