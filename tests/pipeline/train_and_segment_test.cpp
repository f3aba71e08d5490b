#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <limits>

#include "handseg/core/thread_pool.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/labeling/reference_labeling.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/joint_bilateral_filter.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"
#include "support/generated_sessions.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

// The straightforward path: every tree walked node by node on the training-time nodes.
std::vector<std::uint8_t> naive_votes(const Forest& forest, const FeatureMatrix& x) {
  std::vector<std::uint8_t> votes(x.rows, 0);
  for (const Tree& tree : forest.trees())
    for (std::size_t r = 0; r < x.rows; ++r) {
      std::uint32_t i = 0;
      while (!tree.nodes[i].is_leaf())
        i = x.at(r, tree.nodes[i].feature) > tree.nodes[i].threshold ? tree.nodes[i].right : i + 1;
      votes[r] += tree.nodes[i].leaf_class();
    }
  return votes;
}

// Early exit must give exactly [full votes > t] for every threshold, the whole frame and a RoI.
void expect_early_exit_mask_equals_votes(const Segmenter& segmenter, const Frame& frame) {
  Segmenter::Workspace w;
  const cv::Mat votes = segmenter.segment(frame, w, {SegmentOutput::votes});
  const cv::Rect roi(frame.cols() / 4, frame.rows() / 5, frame.cols() / 2, frame.rows() / 2);
  const cv::Mat roi_votes = segmenter.segment(frame, w, {SegmentOutput::votes, roi});
  for (int t = 0; t <= segmenter.trees(); ++t) {
    const cv::Mat mask = segmenter.segment(frame, w, SegmentRequest().with_threshold(t).exactly());
    ASSERT_EQ(cv::countNonZero(mask != (votes > t)), 0) << "threshold " << t;
    const cv::Mat roi_mask = segmenter.segment(
        frame, w, SegmentRequest(SegmentOutput::mask, roi).with_threshold(t).exactly());
    ASSERT_EQ(cv::countNonZero(roi_mask != (roi_votes > t)), 0)
        << "threshold " << t << " in the RoI";
  }
  EXPECT_GT(cv::countNonZero(votes > 0), 0) << "a test that can fail: some pixel has votes";
}

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new testing::TemporaryFolder("pipeline");
    testing::write_generated_sessions(folder_->path(), 3, 3, 100, 128, 96);
    sessions_ = new std::vector<Session>(open_dataset(folder_->path()));
    ModelTrainingOptions o;
    o.forest.trees = 12;
    o.forest.max_depth = 14;
    o.points.skin = o.points.non_skin = 300;
    report_ = new ModelTrainingReport();
    model_ = new Model(train_model(*sessions_, o, {}, {}, report_));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete report_;
    delete sessions_;
    delete folder_;
  }
  // The model's features with its depth probes at the frame's focal length, as training and the
  // segmenter apply them.
  static std::vector<FeatureDescriptor> descriptors_at(const Frame& frame) {
    return depth_probes_for_camera(model_->features.hand_features().descriptors(model_->selected),
                                   frame.intrinsics, model_->features.reference_focal_px, "frame");
  }
  static testing::TemporaryFolder* folder_;
  static std::vector<Session>* sessions_;
  static ModelTrainingReport* report_;
  static Model* model_;
};
testing::TemporaryFolder* Pipeline::folder_ = nullptr;
std::vector<Session>* Pipeline::sessions_ = nullptr;
ModelTrainingReport* Pipeline::report_ = nullptr;
Model* Pipeline::model_ = nullptr;

TEST_F(Pipeline, TrainsAModelWithAChosenThreshold) {
  EXPECT_EQ(model_->selected.size(), 229u);
  EXPECT_EQ(report_->images, 9u);
  EXPECT_GT(report_->points, 9u * 400);
  ASSERT_TRUE(model_->skin_threshold);
  EXPECT_GE(*model_->skin_threshold, 0);
  EXPECT_LE(*model_->skin_threshold, 12);
  EXPECT_GT(report_->oob_accuracy, 0.9);
  EXPECT_GT(report_->training_f1, 0.8);
  EXPECT_EQ(model_->importance.normalized.size(), 229u);
  EXPECT_TRUE(model_->uses_depth());
}

// The segmenter's lazy per-pixel path gives exactly the votes of the straightforward path:
// every pixel's 229 features extracted in bulk, then the forest on that matrix.
TEST_F(Pipeline, SegmenterVotesEqualTheStraightforwardPath) {
  const Session& s = (*sessions_)[1];
  const Frame frame = s.read_frame("000002");
  const Segmenter segmenter(*model_, 2);
  // The forest's votes as they are: every region, however small.
  const SegmentRequest forest_votes = SegmentRequest(SegmentOutput::votes).with_min_hand(0);
  const cv::Mat votes = segmenter.segment(frame, forest_votes);
  const HandFeatures set = model_->features.hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(model_->selected), prepared);
  std::vector<Pixel> valid;
  for (int y = 0; y < frame.rows(); ++y)
    for (int x = 0; x < frame.cols(); ++x)
      if (prepared.depth_valid(x, y))
        valid.emplace_back(x, y);
      else
        EXPECT_EQ(votes.at<std::uint8_t>(y, x), 0) << "invalid depth gets no votes";
  FeatureMatrix x(valid.size(), model_->selected.size());
  HandFeatures::extract(prepared, descriptors_at(frame), valid, x.values.data(), valid.size());
  const auto expected = naive_votes(model_->forest, x);
  for (std::size_t i = 0; i < valid.size(); ++i)
    ASSERT_EQ(votes.at<std::uint8_t>(valid[i]), expected[i]) << valid[i];
  const auto matrix_votes = model_->forest.votes(x, 1);
  EXPECT_TRUE(std::equal(matrix_votes.begin(), matrix_votes.end(), expected.begin()));
  // Any thread count, and a RoI (0 outside, the same inside).
  EXPECT_EQ(cv::norm(Segmenter(*model_, 1).segment(frame, forest_votes), votes, cv::NORM_L1), 0.0);
  // A RoI: 0 outside; inside, the straightforward path on planes prepared for the RoI and its
  // one-pixel surroundings (their Gabor responses come from a transform of that area alone).
  const cv::Rect roi(20, 10, 50, 40);
  const cv::Mat in_roi =
      segmenter.segment(frame, SegmentRequest(SegmentOutput::votes, roi).with_min_hand(0));
  PreparedFrame roi_prepared;
  set.prepare(frame, set.planes_needed(model_->selected), roi_prepared, 2, "frame",
              cv::Rect(roi.x - 1, roi.y - 1, roi.width + 2, roi.height + 2));
  std::vector<Pixel> roi_pixels;
  for (const Pixel& p : valid)
    if (roi.contains(p)) roi_pixels.push_back(p);
  FeatureMatrix roi_x(roi_pixels.size(), model_->selected.size());
  HandFeatures::extract(roi_prepared, descriptors_at(frame), roi_pixels, roi_x.values.data(),
                        roi_pixels.size());
  const auto roi_expected = naive_votes(model_->forest, roi_x);
  for (std::size_t i = 0; i < roi_pixels.size(); ++i)
    ASSERT_EQ(in_roi.at<std::uint8_t>(roi_pixels[i]), roi_expected[i])
        << "RoI pixel " << roi_pixels[i];
  // ...which the whole frame's votes match but for the rare pixel a rounding moves across a split.
  EXPECT_LE(cv::countNonZero(in_roi(roi) != votes(roi)), roi.area() / 200);
  cv::Mat outside = in_roi.clone();
  outside(roi).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  // In two steps; planes prepared for the RoI do not serve the whole frame.
  Segmenter::Workspace roi_only;
  segmenter.prepare(frame, roi_only, "frame", roi);
  EXPECT_EQ(cv::norm(segmenter.prepared_votes(frame, roi_only, roi),
                     segmenter.segment(frame, {SegmentOutput::votes, roi}), cv::NORM_L1),
            0.0);
  EXPECT_THROW(segmenter.prepared_votes(frame, roi_only), Error);
  // A workspace prepared for another frame is refused.
  Segmenter::Workspace other;
  Frame copy = frame;
  copy.depth = frame.depth.clone();
  segmenter.prepare(copy, other);
  EXPECT_THROW(segmenter.prepared_votes(frame, other), Error);
  // A workspace holding this frame's post-filter guide alone lacks the forest's planes.
  Segmenter::Workspace guide_only;
  segmenter.post_filtered(frame, guide_only, cv::Mat(frame.color.size(), CV_8U, cv::Scalar(0)));
  EXPECT_THROW(segmenter.prepared_votes(frame, guide_only), Error);
  // The chosen threshold is the model's; a given one outside 0..trees is refused.
  EXPECT_EQ(segmenter.chosen_threshold(), model_->skin_threshold);
  EXPECT_EQ(segmenter.chosen_threshold(3), 3);
  EXPECT_THROW(segmenter.chosen_threshold(-1), Error);
  EXPECT_THROW(segmenter.chosen_threshold(segmenter.trees() + 1), Error);
}

TEST_F(Pipeline, EarlyExitMaskEqualsTheFullVote) {
  const Segmenter segmenter(*model_, 2);
  expect_early_exit_mask_equals_votes(segmenter, (*sessions_)[0].read_frame("000001"));
  Model without_threshold = *model_;
  without_threshold.skin_threshold.reset();
  Segmenter::Workspace w;
  EXPECT_THROW(Segmenter(without_threshold, 1)
                   .segment((*sessions_)[0].read_frame("000001"), w, SegmentRequest().exactly()),
               Error)
      << "no chosen threshold and none given";
}

// A RoI reaching past INT_MAX is clamped to the frame (its sides overflowed int before): the
// whole frame's votes, and none of a RoI beside the frame.
TEST_F(Pipeline, ARoiOfAnySizeIsClampedToTheFrame) {
  const Segmenter segmenter(*model_, 2);
  const Frame frame = (*sessions_)[0].read_frame("000001");
  Segmenter::Workspace w;
  const cv::Mat whole = segmenter.segment(frame, w, {SegmentOutput::votes});
  const int most = std::numeric_limits<int>::max();
  EXPECT_EQ(
      cv::norm(segmenter.segment(frame, w, {SegmentOutput::votes, cv::Rect(0, 0, most, most)}),
               whole, cv::NORM_INF),
      0.0);
  EXPECT_EQ(
      cv::norm(
          segmenter.segment(
              frame, w, SegmentRequest(SegmentOutput::mask, cv::Rect(5, 5, most, most)).exactly()),
          segmenter.segment(
              frame, w, SegmentRequest(SegmentOutput::mask, cv::Rect(5, 5, 500, 500)).exactly()),
          cv::NORM_INF),
      0.0);
  EXPECT_EQ(cv::countNonZero(segmenter.segment(
                frame, w, {SegmentOutput::votes, cv::Rect(most - 10, 0, 10, 10)})),
            0);
  EXPECT_GT(cv::countNonZero(whole), 0) << "a test that can fail: some pixel has votes";
}

// A program's own pool, installed for a scope, runs the segmenter's stages: the same votes.
TEST_F(Pipeline, ACallersThreadPoolGivesTheSameVotes) {
  const Segmenter segmenter(*model_, 0);
  const Frame frame = (*sessions_)[0].read_frame("000001");
  const cv::Mat on_default = segmenter.segment(frame, {SegmentOutput::votes});
  ThreadPool mine(3);
  const ExecutorScope scope(mine);
  EXPECT_EQ(cv::norm(segmenter.segment(frame, {SegmentOutput::votes}), on_default, cv::NORM_INF),
            0.0);
  EXPECT_GT(cv::countNonZero(on_default), 0) << "a test that can fail: some pixel has votes";
}

// The same on real Kinect frames: noise, holes in the depth, real skin.
TEST_F(Pipeline, FastPathsAreExactOnRealFrames) {
  const std::filesystem::path ntu = std::filesystem::path(HANDSEG_SHARED_DATA) / "ntu";
  if (!std::filesystem::exists(ntu / "P01_G01_01_color.jpg"))
    GTEST_SKIP() << "real recordings not found in " << ntu << ": skipped";
  Intrinsics kinect;  // the data set's generic Kinect v1 focal length
  kinect.fx = 529;
  kinect.fy = 526;
  const Frame frame =
      read_frame(ntu / "P01_G01_01_color.jpg", ntu / "P01_G01_01_depth.png", kinect);
  const Segmenter segmenter(*model_, 2);
  expect_early_exit_mask_equals_votes(segmenter, frame);
  const cv::Mat votes =
      segmenter.segment(frame, SegmentRequest(SegmentOutput::votes).with_min_hand(0));
  const HandFeatures set = model_->features.hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(model_->selected), prepared);
  std::vector<Pixel> valid;
  for (int y = 0; y < frame.rows(); y += 3)  // every third row keeps the naive walk short
    for (int x = 0; x < frame.cols(); ++x)
      if (prepared.depth_valid(x, y)) valid.emplace_back(x, y);
  FeatureMatrix x(valid.size(), model_->selected.size());
  HandFeatures::extract(prepared, descriptors_at(frame), valid, x.values.data(), valid.size());
  const auto expected = naive_votes(model_->forest, x);
  for (std::size_t i = 0; i < valid.size(); ++i)
    ASSERT_EQ(votes.at<std::uint8_t>(valid[i]), expected[i]) << valid[i];
}

TEST_F(Pipeline, ColorOnlyModelsAndFeatureLists) {
  ModelTrainingOptions o;
  o.forest.trees = 4;
  o.forest.max_depth = 8;
  o.points.skin = o.points.non_skin = 100;
  o.features = FeatureChoice::color();
  o.choose_threshold = false;
  const Model color = train_model(*sessions_, o);
  EXPECT_FALSE(color.uses_depth());
  EXPECT_EQ(color.selected.size(), 129u);
  EXPECT_FALSE(color.skin_threshold);
  EXPECT_THROW(Segmenter(color).chosen_threshold(), Error);
  o.features = FeatureChoice::range(0, 26).then(FeatureChoice::range(129, 139));
  o.subset = 5;
  const Model subset = train_model(*sessions_, o);
  EXPECT_EQ(subset.selected.size(), 5u);
  for (auto i : subset.selected) EXPECT_TRUE(i <= 26 || (i >= 129 && i <= 139));
}

// Ground truth from the reference comes close to the exact masks on generated sessions.
TEST_F(Pipeline, ReferenceLabelsAgreeWithExactMasks) {
  double sum = 0;
  int n = 0;
  for (const auto& s : *sessions_) {
    const Frame reference = s.read_reference();
    for (const auto& id : s.frames) {
      const LabelingResult r = label_from_reference(reference.depth, s.read_frame(id).depth);
      cv::Mat predicted = r.mask == 128;
      predicted.setTo(1, predicted);
      sum += count_votes(predicted, s.read_mask(id), 1).f1(0);
      ++n;
    }
  }
  EXPECT_GT(sum / n, 0.85);
}

TEST(PostFilter, IsTheThesisFormula) {
  // Constant color: the range weight is 1 and the filter is the spatial Gaussian average.
  cv::Mat votes(31, 31, CV_8U, cv::Scalar(0));
  votes.at<std::uint8_t>(15, 15) = 100;
  const cv::Mat flat(31, 31, CV_32F, cv::Scalar(50));
  const cv::Mat zero(31, 31, CV_32F, cv::Scalar(0));
  const cv::Mat out = joint_bilateral_filter(votes, {flat, zero, zero});
  double weights = 0;
  for (int dy = -7; dy <= 7; ++dy)
    for (int dx = -7; dx <= 7; ++dx) weights += std::exp(-(dx * dx + dy * dy) / 50.0);
  EXPECT_EQ(out.at<std::uint8_t>(15, 15), static_cast<int>(std::ceil(100.0 / weights)));
  EXPECT_EQ(out.at<std::uint8_t>(15, 23), 0);  // outside the 15 x 15 window
  // A strong CIELAB edge stops the votes: the left half bright, the right dark.
  cv::Mat edge = flat.clone();
  edge(cv::Rect(16, 0, 15, 31)).setTo(0);
  cv::Mat left_votes(31, 31, CV_8U, cv::Scalar(0));
  left_votes(cv::Rect(0, 0, 16, 31)).setTo(60);
  const cv::Mat filtered = joint_bilateral_filter(left_votes, {edge, zero, zero});
  EXPECT_EQ(filtered.at<std::uint8_t>(15, 10), 60);
  EXPECT_EQ(filtered.at<std::uint8_t>(15, 17), 1);  // ceil of a tiny leak
  EXPECT_THROW(joint_bilateral_filter(votes, {flat, zero, zero}, {14, 10, 5}), Error);
}

// Every pixel, where the window's votes are all equal (the filter's shortcut) and where they are
// not, equals (4.8)-(4.11) summed straight, in the image, at its borders and in an area.
TEST(PostFilter, EqualsTheFormulaOnEveryPixel) {
  const int rows = 40, cols = 52, half = 7;
  cv::Mat votes(rows, cols, CV_8U, cv::Scalar(0));
  votes(cv::Rect(20, 0, 32, 40)).setTo(60);  // two constant halves with an edge between
  for (int i = 0; i < 25; ++i)
    votes.at<std::uint8_t>((i * 7) % rows, 30 + (i * 11) % 22) = static_cast<std::uint8_t>(i);
  std::array<cv::Mat, 3> lab;
  for (int c = 0; c < 3; ++c) {
    lab[c].create(rows, cols, CV_32F);
    cv::randu(lab[c], 0.0, 30.0);
  }
  auto formula = [&](int x, int y) {
    double sum = 0, weight = 0;
    for (int yy = std::max(0, y - half); yy <= std::min(rows - 1, y + half); ++yy)
      for (int xx = std::max(0, x - half); xx <= std::min(cols - 1, x + half); ++xx) {
        double d2 = 0;
        for (int c = 0; c < 3; ++c)
          d2 += std::pow(double(lab[c].at<float>(yy, xx)) - lab[c].at<float>(y, x), 2);
        const double w =
            std::exp(-d2 / 200.0) * std::exp(-((xx - x) * (xx - x) + (yy - y) * (yy - y)) / 50.0);
        sum += w * votes.at<std::uint8_t>(yy, xx);
        weight += w;
      }
    return static_cast<int>(std::ceil(sum / weight - 1e-9));
  };
  const cv::Mat out = joint_bilateral_filter(votes, lab, {}, cv::Rect(), 2);
  int constant = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      ASSERT_EQ(out.at<std::uint8_t>(y, x), formula(x, y)) << "at (" << x << ", " << y << ")";
      constant += out.at<std::uint8_t>(y, x) == 0 || out.at<std::uint8_t>(y, x) == 60;
    }
  EXPECT_GT(constant, 200) << "the test needs windows of equal votes";
  const cv::Rect area(3, 30, 20, 10);
  const cv::Mat part = joint_bilateral_filter(votes, lab, {}, area, 1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      ASSERT_EQ(part.at<std::uint8_t>(y, x), area.contains({x, y}) ? formula(x, y) : 0)
          << "at (" << x << ", " << y << ")";
}

}  // namespace
// Data with one class only cannot make a model: an error naming the data set, not a model
// that calls everything hand.
TEST(Training, OneClassDataIsAnErrorNamingTheDataSet) {
  testing::TemporaryFolder dir("one_class");
  SceneParameters p;
  p.cols = 64;
  p.rows = 48;
  write_session(generate_session(p, 2, 5), dir.path() / "s0");
  const auto sessions = open_dataset(dir.path());
  for (const auto& id : sessions[0].frames) {
    cv::Mat mask = sessions[0].read_mask(id);
    mask.setTo(mask_value::non_skin, mask == mask_value::skin);
    ASSERT_TRUE(cv::imwrite(sessions[0].mask(id).string(), mask));
  }
  ModelTrainingOptions o;
  o.forest.trees = 2;
  try {
    train_model(sessions, o);
    ADD_FAILURE() << "a model was trained on non-skin points only";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(sessions[0].folder.string()), std::string::npos) << message;
    EXPECT_NE(message.find("is non-skin"), std::string::npos) << message;
  }
}

}  // namespace handseg
