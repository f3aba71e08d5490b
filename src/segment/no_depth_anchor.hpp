#pragma once
// A hand region counts by the surface it holds with valid depth. A region of the mask with less
// than `min_region_cm2` of it is no hand (a speck of skin color, a fleck of noise: a hand is
// larger), and a no-depth forest's votes on pixels without valid depth (too near the camera,
// sunlight, dark skin), which also fire on skin-colored things far from any hand, count only in a
// region that holds at least `min_cm2` (docs/model-format.md, SegmentRequest::min_hand_cm2 and
// SegmentRequest::no_depth_anchor_cm2). Private to the library.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace handseg::detail {

/// The surface a pixel with valid depth covers, summed per connected region: (z / fx)(z / fy).
struct AnchorCamera {
  double fx = 0, fy = 0;      // the color camera's focal lengths in pixels (> 0)
  double min_cm2 = 0;         // the least surface with depth a region's pixels without it need
  double min_region_cm2 = 0;  // the least surface with depth any region's pixels need
};

/// Clears, within `area`, the mask's (CV_8U, non-zero = hand) pixels whose 8-connected region
/// holds less than `camera.min_region_cm2` of pixels with valid depth, and its pixels without
/// valid depth whose region holds less than `camera.min_cm2` (or than `min_region_cm2`, when
/// that is larger).
void anchor_no_depth_mask(cv::Mat& mask, const cv::Mat& depth, const AnchorCamera& camera,
                          const cv::Rect& area);

/// Marks in `candidates` (CV_8U of the frame's size; written within `area` only) the pixels
/// without valid depth that anchoring can keep: those whose 8-connected region of pixels without
/// depth touches a pixel with depth that `main` (the main forest's mask, or its votes) marks
/// hand. Any other pixel without depth is in no region with depth at any threshold, so its
/// no-depth votes would be anchored away: the no-depth forest need not walk it.
void anchorable_no_depth(const cv::Mat& depth, const cv::Mat& main, const cv::Rect& area,
                         cv::Mat& candidates);

/// What anchor_no_depth_votes reuses from call to call: give one per thread (a segmenter's
/// workspace holds one) so that a frame's buffers are not allocated and faulted in anew.
struct RegionScratch {
  struct Entry {
    double surface;  // of the region's pixels with depth, when the entry is its root
    std::int32_t parent, size, next, head[2], tail[2];
    std::uint8_t reached[2], level;
  };
  std::vector<Entry> entries;
  std::vector<std::uint32_t> order;
  cv::Mat votes, depth;  // the area's, in one run each
};

/// The votes (CV_8U) with every pixel lowered to the largest v <= its votes at which its region
/// of [votes >= v] is kept as above (0 when there is none): thresholding the result at any t
/// gives what anchor_no_depth_mask gives on [votes > t], so a threshold sweep over these votes
/// scores the kept masks (a grey-level area opening by the surface with depth).
void anchor_no_depth_votes(cv::Mat& votes, const cv::Mat& depth, const AnchorCamera& camera,
                           const cv::Rect& area, RegionScratch* scratch = nullptr);

}  // namespace handseg::detail
