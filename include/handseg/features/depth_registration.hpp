#pragma once
// Where a frame's depth lies against its color, and the depth moved back when it lies further off
// than in the frames a model was trained on (docs/features.md, "Depth registration"). A camera
// registers its depth to its color with a calibration; a wrong or missing one leaves the depth a
// few pixels off, and a forest that learnt the hand's outline from depth edges then draws it
// there. The offset is found as the shift that lays the depth's edges (jumps between neighbours
// with depth) on the color's gradient: the mean gradient magnitude under the shifted edge pixels,
// highest at the true offset. No library function does this match of two kinds of edge; OpenCV
// gives the gradient (cv::Sobel) and the shift (cv::warpAffine).

#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

/// The depth's offset against the color, in the frame's pixels: the depth of the point seen at
/// color pixel (x, y) lies at (x + dx, y + dy).
struct DepthOffset {
  int dx = 0;
  int dy = 0;
  // The best shift's mean gradient over the median shift's: 1 when the edges say nothing.
  double contrast = 0.0;
  std::size_t edge_pixels = 0;  // the depth edge pixels it was measured on
};

/// The offsets searched, in pixels at the reference focal length (scaled to a frame's own).
constexpr int kDepthOffsetSearchPx = 8;
/// An estimate counts when its contrast is at least this and it rests on this many edge pixels:
/// real frames with a person or objects in front of a background give 1.6 to 2.5, generated
/// ones 3 to 8; a side view of a desk, whose depth has few jumps, 1.1 to 1.3.
constexpr double kMinDepthOffsetContrast = 1.5;
constexpr std::size_t kMinDepthEdgePixels = 200;

/// Buffers one caller reuses from frame to frame (a frame's gradient and edges), so that an
/// estimate allocates nothing once they are of the frame's size.
struct DepthOffsetScratch {
  cv::Mat gray, smooth, gx, gy, gradient, edge;
  std::vector<cv::Point> edges;
  std::vector<int> at;
  std::vector<double> score;
};

/// The frame's depth offset, searched within kDepthOffsetSearchPx at the reference focal length
/// scaled to the frame's focal length; none when the frame has too few depth edges or its edges
/// do not settle on one shift (kMinDepthOffsetContrast).
std::optional<DepthOffset> estimate_depth_offset(const Frame& frame, double reference_focal_px,
                                                 DepthOffsetScratch* scratch = nullptr);

/// The offsets a model's training frames had, in pixels at the model's reference focal length:
/// the 10th to the 90th percentile of each axis, so that the few frames in the tails (generated
/// scenes drawn with offsets of up to 3 px, a frame whose edges mislead the estimate) do not
/// widen it. Depth within it is left as it is.
struct DepthRegistration {
  int min_dx = 0, max_dx = 0, min_dy = 0, max_dy = 0;
};

/// The registration of frames whose offsets (at the reference focal length) are `offsets`; none
/// with fewer than 10.
std::optional<DepthRegistration> registration_of(std::vector<cv::Point> offsets);

/// Whether a registration read from a file is usable: min <= max, each within the search.
bool is_valid_depth_registration(const DepthRegistration& r);

/// The shift that brings the frame's depth back into `r` (to its nearest edge), in the frame's
/// pixels; (0, 0) when the depth lies within it or its offset cannot be told.
cv::Point registration_shift(const Frame& frame, const DepthRegistration& r,
                             double reference_focal_px, DepthOffsetScratch* scratch = nullptr);

/// What a front end tells its user when a frame's depth was moved by `shift`: that the camera's
/// depth lies further off its color than the model's training frames' did, and by how much.
std::string describe_registration_shift(cv::Point shift);

/// The depth moved by `by` pixels against the color; what comes in from the border has none.
cv::Mat shifted_depth(const cv::Mat& depth, cv::Point by);

}  // namespace handseg
