#pragma once
// A no-depth forest's votes kept only where they join a hand that has depth: the pixels without
// valid depth (too near the camera, sunlight, dark skin) are classified from color and texture
// alone, which also fires on skin-colored things far from any hand; a region of such votes
// counts only where it is connected to at least `min_cm2` of hand pixels with valid depth
// (docs/model-format.md, SegmentRequest::no_depth_anchor_cm2). Private to the library.

#include <opencv2/core.hpp>

namespace handseg::detail {

/// The surface a pixel with valid depth covers, summed per connected region: (z / fx)(z / fy).
struct AnchorCamera {
  double fx = 0, fy = 0;  // the color camera's focal lengths in pixels (> 0)
  double min_cm2 = 0;     // the least area of valid-depth hand a region needs
};

/// Clears, within `area`, the mask's (CV_8U, non-zero = hand) pixels without valid depth whose
/// 8-connected region holds less than `camera.min_cm2` of pixels with valid depth.
void anchor_no_depth_mask(cv::Mat& mask, const cv::Mat& depth, const AnchorCamera& camera,
                          const cv::Rect& area);

/// Marks in `candidates` (CV_8U of the frame's size; written within `area` only) the pixels
/// without valid depth that anchoring can keep: those whose 8-connected region of pixels without
/// depth touches a pixel with depth that `main` (the main forest's mask, or its votes) marks
/// hand. Any other pixel without depth is in no region with depth at any threshold, so its
/// no-depth votes would be anchored away: the no-depth forest need not walk it.
void anchorable_no_depth(const cv::Mat& depth, const cv::Mat& main, const cv::Rect& area,
                         cv::Mat& candidates);

/// The votes (CV_8U) with every pixel without valid depth lowered to the largest v <= its votes
/// at which its region of [votes >= v] is anchored as above (0 when there is none): thresholding
/// the result at any t gives what anchor_no_depth_mask gives on [votes > t], so a threshold
/// sweep over anchored votes scores the anchored masks. Pixels with valid depth keep their votes.
void anchor_no_depth_votes(cv::Mat& votes, const cv::Mat& depth, const AnchorCamera& camera,
                           const cv::Rect& area);

}  // namespace handseg::detail
