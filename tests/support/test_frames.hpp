#pragma once
// Small frames for tests, made in code.

#include <opencv2/core.hpp>

#include <cmath>

#include "handseg/core/frame.hpp"
#include "handseg/core/random.hpp"

namespace handseg::testing {

/// A frame of random colors and random depths in [400, 2000] mm, some pixels invalid.
inline Frame random_frame(int rows, int cols, std::uint64_t seed, double invalid_fraction = 0.05) {
  Random random(seed);
  Frame f;
  f.color.create(rows, cols, CV_8UC3);
  f.depth.create(rows, cols, CV_16UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      f.color.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(random.below(256)), static_cast<uchar>(random.below(256)),
                    static_cast<uchar>(random.below(256)));
      f.depth.at<std::uint16_t>(y, x) = random.uniform() < invalid_fraction
                                            ? 0
                                            : static_cast<std::uint16_t>(400 + random.below(1601));
    }
  return f;
}

/// A sphere of radius `radius_mm` centred on the optical axis at `centre_mm`, focal length f;
/// pixels that miss it have depth 0 (invalid). Depth is the z of the ray's first hit, rounded.
inline Frame sphere_frame(int rows, int cols, double radius_mm, double centre_mm,
                          double f = 525.0) {
  Frame frame;
  frame.color = cv::Mat(rows, cols, CV_8UC3, cv::Scalar(120, 140, 200));
  frame.depth = cv::Mat::zeros(rows, cols, CV_16UC1);
  const double cx = (cols - 1) / 2.0, cy = (rows - 1) / 2.0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      // Ray (a, b, 1) * t; |ray t - (0, 0, c)|^2 = R^2.
      const double a = (x - cx) / f, b = (y - cy) / f;
      const double qa = a * a + b * b + 1.0, qb = -2.0 * centre_mm,
                   qc = centre_mm * centre_mm - radius_mm * radius_mm;
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc < 0.0) continue;
      const double t = (-qb - std::sqrt(disc)) / (2.0 * qa);
      frame.depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(t));
    }
  return frame;
}

}  // namespace handseg::testing
