#pragma once
// Per-frame color constancy, applied to a frame's color before any feature plane is computed,
// so that a model's color and texture features read the scene's colors under a neutral light
// whatever the camera's white balance (docs/features.md). Shades of gray (Finlayson and Trezzi,
// "Shades of Gray and Colour Constancy", 2004): the light's color is estimated as the Minkowski
// p-norm mean of each channel, and each channel is scaled so the three estimates agree; their
// mean is kept, so the frame's brightness is unchanged. Clipped pixels do not count. p = 1 is gray
// world; larger p weighs the bright pixels more, which keeps a frame filled by one colored surface
// (a hand close to the camera, a red mug) closer to its true colors.

#include <opencv2/core.hpp>

#include <array>
#include <cmath>

namespace handseg {

struct ShadesOfGray {
  double p = 6.0;  // the Minkowski norm, 1 (gray world) to 16
};

/// A channel's gain is kept within [1 / kMaxColorGain, kMaxColorGain], so that a frame of one
/// strongly colored surface is not turned gray.
constexpr double kMaxColorGain = 2.0;

/// Pixels with a channel at this value or more are left out of the light's estimate (clipped
/// by the camera).
constexpr int kClippedColor = 250;

inline bool is_valid_shades_of_gray(const ShadesOfGray& s) {
  return std::isfinite(s.p) && s.p >= 1.0 && s.p <= 16.0;
}

/// The gains of the B, G and R channels (CV_8UC3, BGR) that shades of gray applies.
std::array<double, 3> shades_of_gray_gains(const cv::Mat& bgr, const ShadesOfGray& s);

/// A copy of the BGR image (CV_8UC3) with each channel scaled by its gain, rounded and kept
/// within 0..255.
cv::Mat balance_colors(const cv::Mat& bgr, const ShadesOfGray& s);

}  // namespace handseg
