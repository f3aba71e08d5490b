// The no-depth forest: trained on the color and texture features alone, it votes on the pixels
// without valid depth, its votes put on the main forest's scale so that one threshold gives the
// same mask; saved as model format version 5 and checked when loaded.

#include <gtest/gtest.h>

#include "handseg/io/dataset.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"
#include "segment/no_depth_anchor.hpp"
#include "support/error_of.hpp"
#include "support/small_trained_model.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

TEST(NoDepthVotes, KeepTheEndsAndTheThresholdsSide) {
  for (int trees : {1, 2, 30, 60})
    for (int tc = 0; tc < trees; ++tc)
      for (int tm = 0; tm < trees; ++tm) {
        int previous = -1;
        for (int v = 0; v <= trees; ++v) {
          const int mapped = no_depth_votes_on_main_scale(v, tc, tm, trees);
          ASSERT_GE(mapped, previous) << "monotone";
          ASSERT_LE(mapped, trees);
          ASSERT_EQ(mapped > tm, v > tc)
              << trees << " trees, thresholds " << tc << " / " << tm << ", votes " << v;
          previous = mapped;
        }
        ASSERT_EQ(no_depth_votes_on_main_scale(0, tc, tm, trees), 0);
        ASSERT_EQ(no_depth_votes_on_main_scale(trees, tc, tm, trees), trees);
      }
}

class NoDepthForestTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ModelTrainingOptions o = testing::small_model_options();
    o.no_depth_forest = true;
    trained_ = new testing::SmallTrainedModel("no-depth", 500, o);
    model_ = &trained_->model;
    frame_ = &trained_->frame;
  }
  static void TearDownTestSuite() { delete trained_; }
  // The frame with no depth on its left half: where a hand is too near the camera.
  static Frame half_without_depth() {
    Frame f = *frame_;
    f.depth = frame_->depth.clone();
    f.depth(cv::Rect(0, 0, f.cols() / 2, f.rows())).setTo(0);
    return f;
  }
  inline static testing::SmallTrainedModel* trained_ = nullptr;
  inline static const Model* model_ = nullptr;
  inline static const Frame* frame_ = nullptr;
};

TEST_F(NoDepthForestTest, ReadsOnlyColorAndTextureWithTheModelsTreeCount) {
  ASSERT_TRUE(model_->no_depth);
  EXPECT_EQ(model_->no_depth->forest.tree_count(), model_->forest.tree_count());
  for (const auto i : model_->no_depth->selected) EXPECT_FALSE(model_->features.uses_depth(i)) << i;
  EXPECT_GE(model_->no_depth->skin_threshold, 0);
  EXPECT_NE(model_->training.description.find("no-depth forest"), std::string::npos);
}

// Its size is its own: a subset of the main forest's features leaves it that many color and
// texture features, --no-depth-subset another number, and asking for one without the no-depth
// forest is refused instead of ignored.
TEST(NoDepthForestSubset, KeepsAsManyColorAndTextureFeaturesAsAsked) {
  ModelTrainingOptions o = testing::small_model_options();
  o.no_depth_forest = true;
  o.subset = 20;
  o.no_depth_subset = 5;
  const testing::SmallTrainedModel capped("no-depth-subset", 700, o);
  ASSERT_TRUE(capped.model.no_depth);
  EXPECT_EQ(capped.model.selected.size(), 20u);
  EXPECT_EQ(capped.model.no_depth->selected.size(), 5u);
  for (const auto i : capped.model.no_depth->selected)
    EXPECT_FALSE(capped.model.features.uses_depth(i)) << i;
  o.no_depth_subset = 0;
  const testing::SmallTrainedModel as_main("no-depth-subset", 700, o);
  ASSERT_TRUE(as_main.model.no_depth);
  EXPECT_EQ(as_main.model.no_depth->selected.size(), 20u);
  o.no_depth_forest = false;
  o.no_depth_subset = 5;
  EXPECT_NE(testing::error_of([&] {
              testing::SmallTrainedModel("no-depth-subset", 700, o);
            }).find("a no-depth subset of 5 features, but no no-depth forest is asked for"),
            std::string::npos);
}

TEST_F(NoDepthForestTest, VotesOnPixelsWithoutDepthAndLeavesTheOthersAsTheyWere) {
  const Frame f = half_without_depth();
  Model main_only = *model_;
  main_only.no_depth.reset();
  Model color_only = *model_;
  color_only.no_depth.reset();
  color_only.selected = model_->no_depth->selected;
  color_only.forest = model_->no_depth->forest;
  color_only.skin_threshold = model_->no_depth->skin_threshold;
  color_only.importance = {};  // the main forest's, one value per main column
  SegmentRequest raw(SegmentOutput::votes);
  raw.no_depth_anchor_cm2 = 0;  // every no-depth vote
  raw.min_hand_cm2 = 0;         // in every region
  const cv::Mat both = Segmenter(*model_, 2).segment(f, raw),
                main = Segmenter(main_only, 2).segment(f, raw),
                color = Segmenter(color_only, 2).segment(f, raw);
  const int trees = static_cast<int>(model_->forest.tree_count());
  int voted_without_depth = 0;
  for (int y = 0; y < f.rows(); ++y)
    for (int x = 0; x < f.cols(); ++x) {
      const int v = both.at<std::uint8_t>(y, x);
      if (is_valid_depth(f.depth.at<std::uint16_t>(y, x))) {
        ASSERT_EQ(v, main.at<std::uint8_t>(y, x)) << x << "," << y;
      } else {
        ASSERT_EQ(main.at<std::uint8_t>(y, x), 0);
        ASSERT_EQ(v, no_depth_votes_on_main_scale(color.at<std::uint8_t>(y, x),
                                                  color_only.skin_threshold.value(),
                                                  model_->skin_threshold.value(), trees))
            << x << "," << y;
        voted_without_depth += v > 0;
      }
    }
  EXPECT_GT(voted_without_depth, 0) << "a test that can fail: some pixel without depth gets votes";
  EXPECT_EQ(cv::countNonZero(Segmenter(color_only, 2).segment(f, {SegmentOutput::votes}) != color),
            0)
      << "a color-only model keeps every region, with depth or not";
}

TEST_F(NoDepthForestTest, TheEarlyExitMaskIsTheMaskOfTheVotes) {
  const Frame f = half_without_depth();
  const Segmenter s(*model_, 2);
  Segmenter::Workspace w;
  const cv::Mat votes = s.segment(f, w, {SegmentOutput::votes});
  const cv::Rect roi(10, 10, 80, 60);
  const cv::Mat roi_votes = s.segment(f, w, {SegmentOutput::votes, roi});
  for (int t = 0; t < s.trees(); ++t) {
    ASSERT_EQ(cv::countNonZero(s.segment(f, w, SegmentRequest().with_threshold(t).exactly()) !=
                               (votes > t)),
              0)
        << t;
    ASSERT_EQ(
        cv::countNonZero(
            s.segment(f, w, SegmentRequest(SegmentOutput::mask, roi).with_threshold(t).exactly()) !=
            (roi_votes > t)),
        0)
        << t;
  }
}

// By default the no-depth votes count only in regions anchored on 15 cm^2 of hand with depth,
// and every region needs 15 cm^2 with depth; every output and the tracker agree on it.
TEST_F(NoDepthForestTest, NoDepthVotesCountWhereTheyJoinAHandWithDepth) {
  const Frame f = half_without_depth();
  const Segmenter s(*model_, 2);
  Segmenter::Workspace w;
  SegmentRequest raw(SegmentOutput::votes);
  raw.no_depth_anchor_cm2 = 0;
  raw.min_hand_cm2 = 0;
  cv::Mat expected = s.segment(f, w, raw);
  const cv::Mat raw_votes = expected.clone();
  detail::anchor_no_depth_votes(
      expected, f.depth,
      {f.intrinsics.fx, f.intrinsics.fy, SegmentRequest().no_depth_anchor_cm2,
       SegmentRequest().min_hand_cm2},
      cv::Rect(0, 0, f.cols(), f.rows()));
  const cv::Mat votes = s.segment(f, w, {SegmentOutput::votes});
  EXPECT_EQ(cv::countNonZero(votes != expected), 0);
  EXPECT_GT(cv::countNonZero(votes != raw_votes), 0) << "some no-depth votes are not anchored";
  const int t = s.trees() / 2;
  EXPECT_EQ(cv::countNonZero(s.segment(f, w, SegmentRequest().with_threshold(t).exactly()) !=
                             (votes > t)),
            0);
  EXPECT_GT(cv::countNonZero((votes != raw_votes) & (f.depth > 0)), 0)
      << "some regions with depth are too small for a hand";
  // The coarse-to-fine mask keeps no region the rule would clear either.
  const cv::Mat coarse = s.segment(f, w, {});
  cv::Mat kept = coarse.clone();
  detail::anchor_no_depth_mask(kept, f.depth,
                               {f.intrinsics.fx, f.intrinsics.fy, kNoDepthAnchorCm2, kMinHandCm2},
                               cv::Rect(0, 0, f.cols(), f.rows()));
  EXPECT_EQ(cv::countNonZero(kept != coarse), 0);
  EXPECT_GT(cv::countNonZero(coarse), 0);
  SegmentRequest bad;
  bad.no_depth_anchor_cm2 = -1;
  EXPECT_NE(testing::error_of([&] { s.segment(f, w, bad); }).find("no-depth anchor"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] {
              s.segment(f, w, SegmentRequest().with_min_hand(-2));
            }).find("least hand is -2 cm2"),
            std::string::npos);
}

TEST_F(NoDepthForestTest, SavesAsVersion5AndLoadsTheSame) {
  const std::string bytes = serialize_model(*model_);
  EXPECT_EQ(model_file_version(*model_), 5u);
  const Model loaded = deserialize_model(bytes, "m");
  ASSERT_TRUE(loaded.no_depth);
  EXPECT_EQ(serialize_model(loaded), bytes);
  EXPECT_NE(describe_model(loaded).find("no-depth forest: 8 trees"), std::string::npos)
      << describe_model(loaded);
  Model without = *model_;
  without.no_depth.reset();
  EXPECT_EQ(model_file_version(without), 3u) << "models without one keep the older bytes";
  Model with_floor = *model_;
  with_floor.features.depth.missing_depth_floor_mm = 3000;
  const std::string v6 = serialize_model(with_floor);
  EXPECT_EQ(model_file_version(with_floor), 6u);
  const Model floor_loaded = deserialize_model(v6, "m");
  ASSERT_TRUE(floor_loaded.no_depth) << "version 6 keeps the no-depth forest";
  EXPECT_EQ(serialize_model(floor_loaded), v6);
}

// The no-depth forest walks only the pixels anchoring can keep: the anchored votes and exact
// masks are those of every pixel's no-depth votes anchored afterwards, on the whole frame and in
// a RoI, on a frame whose depth is lost on its left half and in a band far from the hand.
TEST_F(NoDepthForestTest, WalkingOnlyWhatAnchoringCanKeepChangesNoVote) {
  Frame f = half_without_depth();
  f.depth(cv::Rect(f.cols() - 12, 0, 12, f.rows())).setTo(0);
  const Segmenter segmenter(*model_, 2);
  const detail::AnchorCamera camera{f.intrinsics.fx, f.intrinsics.fy, 1.0};
  int kept_without_depth = 0;
  for (const std::optional<cv::Rect> roi :
       {std::optional<cv::Rect>(),
        std::optional<cv::Rect>(cv::Rect(10, 8, f.cols() - 30, f.rows() - 20))}) {
    const cv::Rect area = roi ? *roi : cv::Rect(0, 0, f.cols(), f.rows());
    SegmentRequest every(SegmentOutput::votes, roi);
    every.min_hand_cm2 = 0;  // the anchor alone
    SegmentRequest anchored = every;
    every.no_depth_anchor_cm2 = 0;
    anchored.no_depth_anchor_cm2 = camera.min_cm2;
    cv::Mat expected = segmenter.segment(f, every);
    detail::anchor_no_depth_votes(expected, f.depth, camera, area);
    const cv::Mat votes = segmenter.segment(f, anchored);
    EXPECT_EQ(cv::norm(votes, expected, cv::NORM_INF), 0.0);
    kept_without_depth += cv::countNonZero(votes & (f.depth == 0));
    for (const int t : {1, *model_->skin_threshold, 6}) {
      SegmentRequest m(SegmentOutput::mask, roi);
      m.min_hand_cm2 = 0;
      m.no_depth_anchor_cm2 = 0;
      cv::Mat expected_mask = segmenter.segment(f, m.with_threshold(t).exactly());
      detail::anchor_no_depth_mask(expected_mask, f.depth, camera, area);
      m.no_depth_anchor_cm2 = camera.min_cm2;
      EXPECT_EQ(cv::countNonZero(segmenter.segment(f, m) != expected_mask), 0) << "at " << t;
    }
  }
  EXPECT_GT(kept_without_depth, 0) << "a test that can fail: anchored no-depth votes are kept";
}

// The coarse-to-fine mask with anchoring: a patch of the hand's colors without depth, far from
// the hand, which the no-depth forest marks unanchored, is left out; every pixel without depth
// it marks is anchored (anchoring it again changes nothing); and it is the exact anchored mask
// but for a few boundary pixels.
TEST_F(NoDepthForestTest, TheCoarseToFineMaskMarksOnlyAnchoredPixelsWithoutDepth) {
  Frame f = half_without_depth();
  const Segmenter segmenter(*model_, 2);
  const detail::AnchorCamera camera{f.intrinsics.fx, f.intrinsics.fy, 1.0};
  SegmentRequest fast(SegmentOutput::mask);
  fast.no_depth_anchor_cm2 = camera.min_cm2;
  fast.min_hand_cm2 = 0;  // the anchor alone
  // The hand: where the exact mask of the frame with all its depth says so.
  const cv::Rect hand =
      cv::boundingRect(segmenter.segment(*frame_, SegmentRequest(fast).exactly()));
  ASSERT_GE(hand.width, 16);
  ASSERT_GE(hand.height, 16);
  const cv::Rect from(hand.x + (hand.width - 16) / 2, hand.y + (hand.height - 16) / 2, 16, 16);
  const cv::Rect to(hand.x + hand.width / 2 < f.cols() / 2 ? f.cols() - 20 : 4,
                    hand.y + hand.height / 2 < f.rows() / 2 ? f.rows() - 20 : 4, 16, 16);
  ASSERT_TRUE((to & cv::Rect(hand.x - 4, hand.y - 4, hand.width + 8, hand.height + 8)).empty())
      << "the patch lies away from the hand";
  f.color = f.color.clone();
  frame_->color(from).copyTo(f.color(to));
  f.depth(to).setTo(0);
  const cv::Mat mask = segmenter.segment(f, fast);
  cv::Mat anchored = mask.clone();
  detail::anchor_no_depth_mask(anchored, f.depth, camera, cv::Rect(0, 0, f.cols(), f.rows()));
  EXPECT_EQ(cv::countNonZero(anchored != mask), 0);
  EXPECT_EQ(cv::countNonZero(mask(to)), 0) << "the patch far from the hand is not marked";
  SegmentRequest every = fast;
  every.no_depth_anchor_cm2 = 0;
  EXPECT_GT(cv::countNonZero(segmenter.segment(f, every)(to)), 0)
      << "a test that can fail: unanchored, the no-depth forest marks the patch";
  EXPECT_GT(cv::countNonZero(mask & (f.depth == 0)), 0)
      << "a test that can fail: hand pixels without depth are kept";
  const cv::Mat exact = segmenter.segment(f, SegmentRequest(fast).exactly());
  EXPECT_LE(cv::countNonZero(exact != mask), static_cast<int>(mask.total()) / 50);
}

TEST_F(NoDepthForestTest, AFileOrModelThatBreaksItsRulesIsRefused) {
  Model reads_depth = *model_;
  reads_depth.no_depth->selected.back() =
      reads_depth.selected.back();  // a depth feature (the layout's last)
  ASSERT_TRUE(reads_depth.features.uses_depth(reads_depth.no_depth->selected.back()));
  // One rule, one message (check_model), from the reader and the segmenter alike.
  EXPECT_NE(testing::error_of([&] {
              deserialize_model(serialize_model(reads_depth), "m");
            }).find("not a color or texture feature"),
            std::string::npos);
  EXPECT_NE(
      testing::error_of([&] { Segmenter s(reads_depth); }).find("not a color or texture feature"),
      std::string::npos);
  Model no_threshold = *model_;
  no_threshold.no_depth->skin_threshold = -1;
  EXPECT_NE(testing::error_of([&] {
              deserialize_model(serialize_model(no_threshold), "m");
            }).find("both skin thresholds"),
            std::string::npos);
}

}  // namespace
}  // namespace handseg
