// HandTracker: the whole frame first and every full_every-th frame, else the previous hand's
// RoI grown by a quarter on each side; the mask alone (early exit) equals the votes' mask.

#include <gtest/gtest.h>

#include "handseg/io/default_model.hpp"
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

}  // namespace
}  // namespace handseg
