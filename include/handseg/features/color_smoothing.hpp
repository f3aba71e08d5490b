#pragma once
// Gaussian smoothing of a frame's colors before its planes (docs/features.md): the per-pixel
// color features then read a local average, in which a camera's noise is much smaller.

#include <opencv2/core.hpp>

namespace handseg {

/// The largest smoothing a model may ask for (a model file's limit).
constexpr double kMaxColorSmoothingPx = 16.0;

/// `bgr` (CV_8UC3) smoothed by a Gaussian of `sigma_px`, the whole frame even when only an area's
/// planes are wanted (a separable filter, cheap beside the planes; docs/features.md gives its
/// cost), so that an area's colors are exactly the whole frame's.
cv::Mat smoothed_colors(const cv::Mat& bgr, double sigma_px);

}  // namespace handseg
