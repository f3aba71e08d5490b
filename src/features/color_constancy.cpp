// Shades-of-gray color constancy (handseg/features/color_constancy.hpp).

#include "handseg/features/color_constancy.hpp"

#include <algorithm>

#include "handseg/core/error.hpp"

namespace handseg {

std::array<double, 3> shades_of_gray_gains(const cv::Mat& bgr, const ShadesOfGray& s) {
  if (bgr.type() != CV_8UC3 || bgr.empty())
    detail::fail("color constancy: the color image is not a non-empty 8-bit BGR image");
  if (!is_valid_shades_of_gray(s))
    detail::fail("color constancy: shades of gray's norm p is ", s.p, ", not within 1..16");
  // v^p of every 8-bit value, once; the sums are of the image's histogram per channel.
  std::array<double, 256> power{};
  for (int v = 0; v < 256; ++v) power[static_cast<std::size_t>(v)] = std::pow(v / 255.0, s.p);
  // A pixel with a channel at kClippedColor or more is left out: the camera clipped it, so its
  // color is not the light's (with large p the brightest pixels weigh most). When every pixel
  // is, all of them count.
  std::array<std::array<std::uint64_t, 256>, 3> histogram{}, clipped{};
  std::uint64_t kept = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& v = row[x];
      const bool is_clipped =
          v[0] >= kClippedColor || v[1] >= kClippedColor || v[2] >= kClippedColor;
      auto& counts = is_clipped ? clipped : histogram;
      for (std::size_t c = 0; c < 3; ++c) ++counts[c][v[static_cast<int>(c)]];
      kept += is_clipped ? 0 : 1;
    }
  }
  if (kept == 0) {
    histogram = clipped;
    kept = bgr.total();
  }
  std::array<double, 3> light{};
  for (std::size_t c = 0; c < 3; ++c) {
    double sum = 0.0;
    for (std::size_t v = 0; v < 256; ++v) sum += static_cast<double>(histogram[c][v]) * power[v];
    light[c] = std::pow(sum / static_cast<double>(kept), 1.0 / s.p);
  }
  const double mean = (light[0] + light[1] + light[2]) / 3.0;
  std::array<double, 3> gains{1.0, 1.0, 1.0};
  if (mean <= 0.0) return gains;  // a black frame: nothing to balance
  for (std::size_t c = 0; c < 3; ++c)
    gains[c] = light[c] > 0.0 ? std::clamp(mean / light[c], 1.0 / kMaxColorGain, kMaxColorGain)
                              : kMaxColorGain;
  return gains;
}

cv::Mat balance_colors(const cv::Mat& bgr, const ShadesOfGray& s) {
  const std::array<double, 3> gains = shades_of_gray_gains(bgr, s);
  cv::Mat table(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v)
    for (int c = 0; c < 3; ++c)
      table.at<cv::Vec3b>(0, v)[c] =
          cv::saturate_cast<std::uint8_t>(v * gains[static_cast<std::size_t>(c)]);
  cv::Mat out;
  cv::LUT(bgr, table, out);
  return out;
}

}  // namespace handseg
