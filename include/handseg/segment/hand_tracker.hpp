#pragma once
// Segmenting a stream of frames, as a camera node does: each frame is segmented inside the
// region of interest around the hand of the previous frame (§3.4 at run time), the whole frame
// when there was no confident hand (a region too small for a hand is not followed), when the
// RoI has held none for a few frames, and every N-th frame. The logic of `handseg live` and of the
// ROS node, free of any framework, so that another (a ROS 2 node) wraps it in a few lines.

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>

#include "handseg/core/frame.hpp"
#include "handseg/segment/roi.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg {

struct HandTrackerOptions {
  std::optional<int> threshold;  // votes > threshold is hand; none: the model's chosen one
  bool post_filter =
      false;  // the joint bilateral post-filter first (§4.4); then none takes its threshold
  bool track_roi = true;  // segment the previous frame's hand RoI only
  int full_every = 15;    // and the whole frame every N-th frame, to find a lost hand (0: never)
  int lost_after = 1;     // and the whole frame after this many frames in a row whose RoI held
                          // no confident hand (0: never)
  double min_hand_cm2 = kMinHandCm2;  // a region with less surface with depth is no hand
                                      // (SegmentRequest::min_hand_cm2), and one smaller than
                                      // this at its mean depth no confident hand: the whole
                                      // frame is searched again instead of following it
  double min_valid_depth = 0.5;       // TrackedFrame::depth_missing below this share of valid depth
  double no_depth_anchor_cm2 = kNoDepthAnchorCm2;  // a no-depth forest's votes count where
                                                   // they join this much hand with depth
                                                   // (SegmentRequest::no_depth_anchor_cm2)
  bool votes = true;   // also the votes map; false: the mask alone, faster (the post-filter
                       // needs the votes)
  bool exact = false;  // with votes false: every pixel walked (the mask of the votes) instead
                       // of the coarse-to-fine path (SegmentRequest::exact)
  double exit_risk = CoarseToFine().exit_risk;  // the coarse-to-fine path's early exit
                                                // (CoarseToFine::exit_risk)
};

struct TrackedFrame {
  cv::Mat votes;  // CV_8U, 0..trees (post-filtered when asked); 0 outside `area`; empty without
                  // options.votes
  cv::Mat mask;   // CV_8U, 255 hand
  std::optional<cv::Rect> area;  // what was segmented; nothing: the whole frame
  std::optional<Roi> hand;       // the RoI (§3.4) of the largest hand region of `mask`, if any
  double hand_cm2 = 0;           // that region's area in cm^2 at its mean depth (0: no hand)
  bool confident = false;        // hand_cm2 >= options.min_hand_cm2: the next frame follows it
  double valid_depth = 1;        // the share of `area`'s pixels (the frame's) with valid depth
  // Most of what was segmented has no depth (too close to the camera, sunlight, dark or shiny
  // surfaces): a model that reads depth cannot see a hand there (docs/cameras.md).
  bool depth_missing = false;
};

/// One per stream (it keeps the previous frame's hand); not to be shared between threads.
class HandTracker {
 public:
  /// Throws `Error` when no threshold is given and the model has none chosen.
  explicit HandTracker(std::shared_ptr<const Segmenter> segmenter, HandTrackerOptions options = {});

  /// Segments the next frame of the stream. `what` names it in error messages.
  TrackedFrame track(const Frame& frame, const std::string& what = "frame");

  /// Forgets the previous frame: the next one is segmented whole.
  void reset();

  /// Does the one-off work of the first frame of `size` now (Segmenter::warm_up), so that the
  /// stream's first frame is as fast as the next: call it when the camera's size is known.
  void warm_up(cv::Size size) { segmenter_->warm_up(workspace_, size); }

  const Segmenter& segmenter() const { return *segmenter_; }
  int threshold() const { return threshold_; }

 private:
  std::shared_ptr<const Segmenter> segmenter_;
  HandTrackerOptions options_;
  int threshold_ = 0;
  Segmenter::Workspace workspace_;
  std::optional<Roi> previous_hand_;  // the last confident hand, followed while it is not lost
  cv::Size previous_size_;
  long long frames_ = 0;
  int unconfident_ = 0;  // frames in a row whose RoI held no confident hand
};

/// The RoI (§3.4) of the largest connected region of a 255-hand mask, with its depth; nothing
/// when the mask has no hand pixel or the region has no valid depth; an error when the mask is
/// not a non-empty CV_8U image. `area_cm2`, when given, receives the region's area in cm^2 at
/// its mean valid depth (0 with no RoI).
std::optional<Roi> hand_roi(const cv::Mat& mask, const cv::Mat& depth, double focal_length,
                            double* area_cm2 = nullptr);

}  // namespace handseg
