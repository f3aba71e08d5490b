#pragma once
// The post-filter of §4.4, (4.8)-(4.11): a joint bilateral filter of the votes map
// guided by the color image in CIELAB. Our own: cv::ximgproc::jointBilateralFilter uses the L1
// color distance and a round window, the thesis the Euclidean CIELAB distance and a square one.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/segment/post_filter_parameters.hpp"

namespace handseg {

/// P~(x) = sum_i g_r(|Lab(x_i) - Lab(x)|) g_s(|x_i - x|) P(x_i) / sum_i of the weights, over the
/// window's pixels inside the image, g(c) = exp(-c^2 / (2 sigma^2)) (the minus sign the thesis's
/// (4.11) drops). Returns ceil(P~) as CV_8U: [ceil(P~) > t] is exactly [P~ > t] for integer t.
/// Only the pixels of `area` (the whole image when empty) are filtered; the rest are 0.
inline cv::Mat joint_bilateral_filter(const cv::Mat& votes, const std::array<cv::Mat, 3>& lab,
                                      const PostFilterParameters& p = {},
                                      cv::Rect area = cv::Rect(), int threads = 0) {
  if (votes.type() != CV_8UC1) detail::fail("post-filter: the votes map must be CV_8U");
  for (const auto& plane : lab)
    if (plane.type() != CV_32F || plane.size() != votes.size())
      detail::fail("post-filter: Lab planes must be CV_32F of the votes' size");
  if (p.window < 1 || p.window % 2 == 0)
    detail::fail("post-filter: the window must be odd, not ", p.window);
  const cv::Rect full(0, 0, votes.cols, votes.rows);
  area = area.area() > 0 ? (area & full) : full;
  const int half = p.window / 2;
  std::vector<double> spatial(static_cast<std::size_t>(p.window * p.window));
  for (int dy = -half; dy <= half; ++dy)
    for (int dx = -half; dx <= half; ++dx)
      spatial[static_cast<std::size_t>((dy + half) * p.window + dx + half)] =
          std::exp(-(dx * dx + dy * dy) / (2 * p.sigma_s * p.sigma_s));
  const double range_coefficient = -1.0 / (2 * p.sigma_r * p.sigma_r);
  // Where every vote in the window is the same, the weighted mean is that vote whatever the
  // weights: no exp needed. The window's minimum and maximum (OpenCV's erosion and dilation
  // ignore pixels outside the image, as the window does) find those pixels.
  const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.window, p.window));
  cv::Mat lowest, highest;
  cv::erode(votes, lowest, window);
  cv::dilate(votes, highest, window);
  cv::Mat out(votes.size(), CV_8U, cv::Scalar(0));
  parallel_for(static_cast<std::size_t>(area.height), threads, [&](std::size_t row) {
    const int y = area.y + static_cast<int>(row);
    const std::uint8_t* low = lowest.ptr<std::uint8_t>(y);
    const std::uint8_t* high = highest.ptr<std::uint8_t>(y);
    for (int x = area.x; x < area.x + area.width; ++x) {
      if (low[x] == high[x]) {
        out.at<std::uint8_t>(y, x) = low[x];
        continue;
      }
      const float l0 = lab[0].at<float>(y, x), a0 = lab[1].at<float>(y, x),
                  b0 = lab[2].at<float>(y, x);
      double sum = 0, weight = 0;
      for (int yy = std::max(0, y - half); yy <= std::min(votes.rows - 1, y + half); ++yy) {
        const float* L = lab[0].ptr<float>(yy);
        const float* A = lab[1].ptr<float>(yy);
        const float* B = lab[2].ptr<float>(yy);
        const std::uint8_t* v = votes.ptr<std::uint8_t>(yy);
        const double* s = spatial.data() + (yy - y + half) * p.window + half;
        for (int xx = std::max(0, x - half); xx <= std::min(votes.cols - 1, x + half); ++xx) {
          const double dl = L[xx] - l0, da = A[xx] - a0, db = B[xx] - b0;
          const double w = std::exp(range_coefficient * (dl * dl + da * da + db * db)) * s[xx - x];
          sum += w * v[xx];
          weight += w;
        }
      }
      out.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::ceil(sum / weight - 1e-9));
    }
  });
  return out;
}

}  // namespace handseg
