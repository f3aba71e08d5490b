// HandTracker: the whole frame first and every full_every-th frame, else the previous hand's
// RoI grown by a quarter on each side; the mask alone (early exit) equals the votes' mask; the
// hand's RoI is that of the mask's largest region.

#include <gtest/gtest.h>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/labeling/roi.hpp"
#include "handseg/segment/hand_tracker.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {
namespace {

std::vector<Frame> stream(int frames) {
  SceneParameters p;
  p.cols = 160;
  p.rows = 120;
  std::vector<Frame> out;
  for (const auto& f : generate_session(p, frames, 41).frames) out.push_back(f.frame);
  return out;
}

std::shared_ptr<const Segmenter> default_segmenter() {
  static const auto segmenter = std::make_shared<const Segmenter>(load_default_model(), 2);
  return segmenter;
}

TEST(HandTracker, SegmentsThePreviousHandsGrownRoiAndTheWholeFrameEveryNth) {
  HandTrackerOptions options;
  options.full_every = 3;
  HandTracker tracker(default_segmenter(), options);
  const std::vector<Frame> frames = stream(5);
  std::optional<Roi> previous;
  int tracked_in_roi = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TrackedFrame t = tracker.track(frames[i]);
    ASSERT_EQ(t.mask.size(), frames[i].color.size());
    if (i % 3 == 0 || !previous) {
      EXPECT_FALSE(t.area) << "frame " << i << " is segmented whole";
    } else {
      ASSERT_TRUE(t.area) << "frame " << i;
      const cv::Rect r = previous->rect;
      EXPECT_EQ(*t.area, cv::Rect(r.x - r.width / 4, r.y - r.height / 4, r.width + 2 * (r.width / 4),
                                  r.height + 2 * (r.height / 4)) & cv::Rect(0, 0, 160, 120));
      EXPECT_EQ(cv::countNonZero(t.votes(*t.area) > tracker.threshold()),
                cv::countNonZero(t.mask)) << "nothing outside the RoI";
      ++tracked_in_roi;
    }
    previous = t.hand;
  }
  EXPECT_GT(tracked_in_roi, 0) << "a test that can fail: the default model finds the generated hand";
}

TEST(HandTracker, TheMaskAloneEqualsTheMaskOfTheVotes) {
  HandTrackerOptions with_votes, mask_only;
  mask_only.votes = false;
  HandTracker a(default_segmenter(), with_votes), b(default_segmenter(), mask_only);
  for (const Frame& frame : stream(4)) {
    const TrackedFrame x = a.track(frame), y = b.track(frame);
    EXPECT_TRUE(y.votes.empty());
    ASSERT_FALSE(x.votes.empty());
    EXPECT_EQ(cv::countNonZero(x.mask != y.mask), 0);
    EXPECT_EQ(x.area, y.area);
    ASSERT_EQ(bool(x.hand), bool(y.hand));
    if (x.hand) {
      EXPECT_EQ(x.hand->rect, y.hand->rect);
    }
  }
}

TEST(HandTracker, ResetSegmentsTheNextFrameWhole) {
  HandTracker tracker(default_segmenter());
  const std::vector<Frame> frames = stream(2);
  ASSERT_TRUE(tracker.track(frames[0]).hand) << "the default model finds the generated hand";
  EXPECT_TRUE(tracker.track(frames[1]).area);
  tracker.reset();
  EXPECT_FALSE(tracker.track(frames[1]).area);
}

// A 255-mask of a 40x40 hand and a 4x4 false positive near the top-left corner, at 0.8 m.
struct TwoRegions {
  cv::Mat mask = cv::Mat(120, 160, CV_8U, cv::Scalar(0));
  cv::Mat depth = cv::Mat(120, 160, CV_16U, cv::Scalar(800));
  TwoRegions() {
    mask(cv::Rect(90, 60, 40, 40)).setTo(255);
    mask(cv::Rect(5, 5, 4, 4)).setTo(255);
  }
  // The data set's coding (128 = skin) of the given rectangles.
  cv::Mat coded(std::initializer_list<cv::Rect> skin) const {
    cv::Mat out(mask.size(), CV_8U, cv::Scalar(mask_value::non_skin));
    for (const cv::Rect& r : skin) out(r).setTo(mask_value::skin);
    return out;
  }
};

TEST(HandRoi, IsTheRoiOfTheLargestRegionAlone) {
  const TwoRegions m;
  const std::optional<Roi> roi = hand_roi(m.mask, m.depth, 525);
  const std::optional<Roi> hand = roi_from_mask(m.coded({cv::Rect(90, 60, 40, 40)}), m.depth, 525);
  const std::optional<Roi> both =
      roi_from_mask(m.coded({cv::Rect(90, 60, 40, 40), cv::Rect(5, 5, 4, 4)}), m.depth, 525);
  ASSERT_TRUE(roi && hand && both);
  EXPECT_EQ(roi->rect, hand->rect);
  EXPECT_EQ(roi->centre, hand->centre);
  EXPECT_DOUBLE_EQ(roi->radius_px, hand->radius_px);
  EXPECT_NE(both->rect, hand->rect) << "a test that can fail: the false positive would move the RoI";
}

TEST(HandRoi, NothingForAnEmptyMaskAndAnErrorForAWrongOne) {
  const TwoRegions m;
  EXPECT_FALSE(hand_roi(cv::Mat::zeros(m.mask.size(), CV_8U), m.depth, 525));
  EXPECT_FALSE(hand_roi(m.mask, cv::Mat::zeros(m.depth.size(), CV_16U), 525)) << "no valid depth";
  EXPECT_THROW(hand_roi(cv::Mat(), m.depth, 525), Error);
  cv::Mat wide;
  m.mask.convertTo(wide, CV_16U);
  EXPECT_THROW(hand_roi(wide, m.depth, 525), Error);
}

}  // namespace
}  // namespace handseg
