// HandTracker: the whole frame first and every full_every-th frame, else the previous hand's
// RoI grown by a quarter on each side; the exact mask alone (early exit) equals the votes' mask;
// the hand's RoI is that of the mask's largest region.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/segment/roi.hpp"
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
      EXPECT_EQ(*t.area, cv::Rect(r.x - r.width / 4, r.y - r.height / 4,
                                  r.width + 2 * (r.width / 4), r.height + 2 * (r.height / 4)) &
                             cv::Rect(0, 0, 160, 120));
      EXPECT_EQ(cv::countNonZero(t.votes(*t.area) > tracker.threshold()), cv::countNonZero(t.mask))
          << "nothing outside the RoI";
      ++tracked_in_roi;
    }
    previous = t.confident ? t.hand : std::nullopt;  // a blob too small for a hand is not followed
  }
  EXPECT_GT(tracked_in_roi, 0)
      << "a test that can fail: the default model finds the generated hand";
}

TEST(HandTracker, TheExactMaskAloneEqualsTheMaskOfTheVotesAndTheCoarseOneIsClose) {
  HandTrackerOptions with_votes, mask_only, coarse;
  mask_only.votes = coarse.votes = false;
  mask_only.exact = true;
  HandTracker a(default_segmenter(), with_votes), b(default_segmenter(), mask_only),
      c(default_segmenter(), coarse);
  for (const Frame& frame : stream(4)) {
    const TrackedFrame x = a.track(frame), y = b.track(frame), z = c.track(frame);
    EXPECT_TRUE(y.votes.empty());
    ASSERT_FALSE(x.votes.empty());
    EXPECT_EQ(cv::countNonZero(x.mask != y.mask), 0);
    EXPECT_LE(cv::countNonZero(x.mask != z.mask), static_cast<int>(x.mask.total() / 50))
        << "the coarse-to-fine mask";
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

// The threshold through the segmenter's resolver: given, the model's own, the post-filter's; a
// given one outside the trees' votes and a missing one are errors.
TEST(HandTracker, ItsThresholdIsTheGivenOneOrTheModels) {
  const auto segmenter = default_segmenter();
  EXPECT_EQ(HandTracker(segmenter).threshold(), segmenter->model().skin_threshold.value());
  HandTrackerOptions given;
  given.threshold = 7;
  EXPECT_EQ(HandTracker(segmenter, given).threshold(), 7);
  given.threshold = segmenter->trees() + 1;
  EXPECT_THROW(HandTracker(segmenter, given), Error);
  Model unchosen = segmenter->model();
  unchosen.skin_threshold.reset();
  unchosen.filtered_skin_threshold = 12;
  unchosen.no_depth.reset();  // a no-depth forest needs the model's threshold
  const auto without = std::make_shared<const Segmenter>(std::move(unchosen), 1);
  EXPECT_THROW(HandTracker{without}, Error) << "no threshold chosen and none given";
  HandTrackerOptions filtered;
  filtered.post_filter = true;
  EXPECT_EQ(HandTracker(without, filtered).threshold(), 12);
}

// The no-depth anchor reaches the segmenter: anchoring only lowers the votes of pixels without
// depth, so the votes without it are at least those with it, the same on pixels with depth, and
// the tracker's equal the segmenter's request with the same anchor.
TEST(HandTracker, PassesItsNoDepthAnchorToTheSegmenter) {
  const auto segmenter = default_segmenter();
  Frame frame = stream(1)[0];
  frame.depth = frame.depth.clone();
  frame.depth(cv::Rect(0, 0, frame.cols(), frame.rows() / 2)).setTo(0);  // the top half
  HandTrackerOptions every_vote;
  every_vote.no_depth_anchor_cm2 = 0;
  const cv::Mat all = HandTracker(segmenter, every_vote).track(frame).votes;
  const cv::Mat anchored = HandTracker(segmenter).track(frame).votes;
  SegmentRequest request(SegmentOutput::votes);
  request.no_depth_anchor_cm2 = 0;
  EXPECT_EQ(cv::norm(all, segmenter->segment(frame, request), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(all < anchored), 0);
  const cv::Mat with_depth = frame.depth > 0;
  EXPECT_EQ(cv::countNonZero((all != anchored) & with_depth), 0);
  every_vote.no_depth_anchor_cm2 = -1;
  EXPECT_THROW(HandTracker(segmenter, every_vote), Error);
}

// A generated session's reference frame (no hand, its color gray) with a small square of its
// first frame's hand pasted in on the other side of the image: a false blob far from where the
// hand then is.
struct FalseBlobThenHand {
  Frame false_blob, hand;
  FalseBlobThenHand() {
    SceneParameters p;
    p.cols = 160;
    p.rows = 120;
    const SyntheticSession s = generate_session(p, 2, 41);
    const cv::Mat skin = s.frames[0].exact_mask == mask_value::skin;
    cv::Mat inside;
    cv::distanceTransform(skin, inside, cv::DIST_L2, 3);
    cv::Point deepest;
    cv::minMaxLoc(inside, nullptr, nullptr, nullptr, &deepest);
    const int x = std::clamp(deepest.x - 3, 0, p.cols - 7),
              y = std::clamp(deepest.y - 3, 0, p.rows - 7);
    // The square goes to the corner farthest from the next frame's hand, so that a RoI around
    // it holds little of that hand.
    const cv::Moments next_hand = cv::moments(s.frames[1].exact_mask == mask_value::skin, true);
    const cv::Point2d centre(next_hand.m10 / next_hand.m00, next_hand.m01 / next_hand.m00);
    cv::Point corner(2, 2);
    for (const cv::Point c :
         {cv::Point(p.cols - 9, 2), cv::Point(2, p.rows - 9), cv::Point(p.cols - 9, p.rows - 9)})
      if (cv::norm(cv::Point2d(c) - centre) > cv::norm(cv::Point2d(corner) - centre)) corner = c;
    const cv::Rect from(x, y, 7, 7), to(corner.x, corner.y, 7, 7);
    // A gray, flat wall elsewhere: the square is the frame's only skin-colored region and its
    // only shape, whatever the model.
    false_blob = s.reference;
    false_blob.color = cv::Mat(s.reference.color.size(), CV_8UC3, cv::Scalar::all(128));
    double far_mm = 0;
    cv::minMaxLoc(s.reference.depth, nullptr, &far_mm);
    false_blob.depth = cv::Mat(s.reference.depth.size(), CV_16UC1, cv::Scalar(far_mm));
    s.frames[0].frame.color(from).copyTo(false_blob.color(to));
    s.frames[0].frame.depth(from).copyTo(false_blob.depth(to));
    hand = s.frames[1].frame;
  }
};

TEST(HandTracker, AFalseBlobTooSmallForAHandIsNotFollowed) {
  const FalseBlobThenHand f;
  HandTrackerOptions o;
  o.votes = false;
  o.full_every = 0;    // only the confidence rule sends it back to the whole frame
  o.min_hand_cm2 = 0;  // every region: the square is marked
  HandTracker probe(default_segmenter(), o);
  const TrackedFrame blob = probe.track(f.false_blob);
  probe.reset();
  const TrackedFrame whole = probe.track(f.hand);
  ASSERT_TRUE(blob.hand) << "the default model marks the pasted square of hand";
  ASSERT_TRUE(whole.hand) << "and the hand of the next frame";
  ASSERT_LT(2 * blob.hand_cm2, whole.hand_cm2);
  o.min_hand_cm2 = (blob.hand_cm2 + whole.hand_cm2) / 2;

  HandTracker tracker(default_segmenter(), o);
  const TrackedFrame first = tracker.track(f.false_blob);
  EXPECT_FALSE(first.confident);
  const TrackedFrame next = tracker.track(f.hand);
  EXPECT_FALSE(next.area) << "the whole frame is searched, not the false blob's RoI";
  HandTracker fresh(default_segmenter(), o);  // its first frame is segmented whole
  EXPECT_EQ(cv::countNonZero(next.mask != fresh.track(f.hand).mask), 0);
  EXPECT_TRUE(next.confident);

  // A test that can fail: following every blob (no size rule) misses the hand in its RoI.
  o.min_hand_cm2 = 0;
  HandTracker follower(default_segmenter(), o);
  follower.track(f.false_blob);
  const TrackedFrame followed = follower.track(f.hand);
  EXPECT_TRUE(followed.area);
  EXPECT_LT(cv::countNonZero(followed.mask), cv::countNonZero(whole.mask) / 2);
}

TEST(HandTracker, TheWholeFrameAgainAfterLostAfterFramesWithoutAHand) {
  const FalseBlobThenHand f;
  Frame empty = f.false_blob;
  empty.color = f.hand.color.clone();
  empty.depth = f.hand.depth.clone();
  empty.color.setTo(cv::Scalar(40, 40, 40));  // a dark, flat frame: no hand anywhere
  HandTrackerOptions o;
  o.votes = false;
  o.full_every = 0;
  o.lost_after = 2;
  HandTracker tracker(default_segmenter(), o);
  ASSERT_TRUE(tracker.track(f.hand).confident);
  EXPECT_TRUE(tracker.track(empty).area) << "lost once: the same RoI";
  EXPECT_TRUE(tracker.track(empty).area) << "lost twice: the same RoI";
  EXPECT_FALSE(tracker.track(empty).area) << "then the whole frame";
}

TEST(HandTracker, SaysWhenMostOfTheFrameHasNoDepth) {
  const FalseBlobThenHand f;
  HandTracker tracker(default_segmenter());
  const TrackedFrame with_depth = tracker.track(f.hand);
  EXPECT_FALSE(with_depth.depth_missing);
  EXPECT_GT(with_depth.valid_depth, 0.5);
  Frame no_depth = f.hand;
  no_depth.depth = cv::Mat::zeros(f.hand.depth.size(), CV_16U);
  no_depth.depth(cv::Rect(0, 0, 160, 30)).setTo(900);  // a quarter of the frame keeps its depth
  tracker.reset();
  const TrackedFrame without = tracker.track(no_depth);
  EXPECT_TRUE(without.depth_missing);
  EXPECT_NEAR(without.valid_depth, 0.25, 1e-9);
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
  EXPECT_NE(both->rect, hand->rect)
      << "a test that can fail: the false positive would move the RoI";
}

TEST(HandRoi, TheAreaIsTheLargestRegionsAtItsDepth) {
  const TwoRegions m;
  double cm2 = -1;
  ASSERT_TRUE(hand_roi(m.mask, m.depth, 525, &cm2));
  const double pixel_mm = 800.0 / 525;
  EXPECT_NEAR(cm2, 40 * 40 * pixel_mm * pixel_mm / 100, 1e-9);
}

TEST(HandRoi, NothingForAnEmptyMaskAndAnErrorForAWrongOne) {
  const TwoRegions m;
  EXPECT_FALSE(hand_roi(cv::Mat::zeros(m.mask.size(), CV_8U), m.depth, 525));
  EXPECT_FALSE(hand_roi(m.mask, cv::Mat::zeros(m.depth.size(), CV_16U), 525)) << "no valid depth";
  EXPECT_THROW(hand_roi(cv::Mat(), m.depth, 525), Error);
  cv::Mat wide;
  m.mask.convertTo(wide, CV_16U);
  EXPECT_THROW(hand_roi(wide, m.depth, 525), Error);
  EXPECT_THROW(hand_roi(m.mask, cv::Mat(10, 10, CV_16U, cv::Scalar(800)), 525), Error);
}

}  // namespace
}  // namespace handseg
