#pragma once
// Gaussian smoothing of a frame's colors before its planes (docs/features.md): the per-pixel
// color features then read a local average, in which a camera's noise is much smaller.

#include <opencv2/core.hpp>

namespace handseg {

/// The largest smoothing a model may ask for (a model file's limit).
constexpr double kMaxColorSmoothingPx = 16.0;

/// Whether `sigma_px` is a smoothing a model may ask for: 0 (none) to kMaxColorSmoothingPx.
inline bool is_valid_color_smoothing(double sigma_px) {
  return sigma_px >= 0.0 && sigma_px <= kMaxColorSmoothingPx;  // false for NaN
}

/// `bgr` (CV_8UC3) smoothed by a Gaussian of `sigma_px`, the whole frame even when only an area's
/// planes are wanted (a separable filter, cheap beside the planes; docs/features.md gives its
/// cost), so that an area's colors are exactly the whole frame's.
cv::Mat smoothed_colors(const cv::Mat& bgr, double sigma_px);

}  // namespace handseg
