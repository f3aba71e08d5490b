#pragma once
// Plots drawn with OpenCV: F1 over the threshold (like Fig. 3.10 / 3.11) and the scaled
// importance of every feature colored by group (like Fig. 4.2).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace handseg {

struct PlotSeries {
  std::string label;
  std::vector<double> values;  // y in [0, 1] for x = 0, 1, ...
  cv::Scalar color;
};

namespace detail {
inline void axis_text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.42) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar::all(40), 1,
              cv::LINE_AA);
}
}  // namespace detail

/// Line plot of series over x = 0..n-1 with y from 0 to 1 (as percent), a marker at `mark_x`.
inline cv::Mat line_plot(const std::vector<PlotSeries>& series, const std::string& title,
                         const std::string& x_label, int mark_x = -1, cv::Size size = {720, 420}) {
  cv::Mat image(size, CV_8UC3, cv::Scalar::all(255));
  const int left = 60, right = 20, top = 36, bottom = 50;
  const int w = size.width - left - right, h = size.height - top - bottom;
  std::size_t n = 1;
  for (const auto& s : series) n = std::max(n, s.values.size());
  auto px = [&](double x) {
    return left + static_cast<int>(std::lround(x / std::max<double>(1, n - 1) * w));
  };
  auto py = [&](double y) {
    return top + h - static_cast<int>(std::lround(std::clamp(y, 0.0, 1.0) * h));
  };
  for (int k = 0; k <= 10; ++k) {
    const int y = py(k / 10.0);
    cv::line(image, {left, y}, {left + w, y}, cv::Scalar::all(k % 5 ? 235 : 210), 1);
    detail::axis_text(image, std::to_string(k * 10) + "%", {8, y + 4});
  }
  const int step = std::max<int>(1, static_cast<int>(n / 10));
  for (std::size_t x = 0; x < n; x += static_cast<std::size_t>(step)) {
    cv::line(image, {px(static_cast<double>(x)), top + h},
             {px(static_cast<double>(x)), top + h + 4}, cv::Scalar::all(80), 1);
    detail::axis_text(image, std::to_string(x), {px(static_cast<double>(x)) - 6, top + h + 18});
  }
  cv::rectangle(image, {left, top}, {left + w, top + h}, cv::Scalar::all(80), 1);
  if (mark_x >= 0)
    cv::line(image, {px(mark_x), top}, {px(mark_x), top + h}, cv::Scalar(160, 160, 160), 1,
             cv::LINE_AA);
  int legend_y = top + h - 18 * static_cast<int>(series.size()) - 6;
  for (const auto& s : series) {
    for (std::size_t x = 1; x < s.values.size(); ++x)
      cv::line(image, {px(static_cast<double>(x - 1)), py(s.values[x - 1])},
               {px(static_cast<double>(x)), py(s.values[x])}, s.color, 2, cv::LINE_AA);
    cv::line(image, {left + w - 170, legend_y - 4}, {left + w - 150, legend_y - 4}, s.color, 2);
    detail::axis_text(image, s.label, {left + w - 145, legend_y});
    legend_y += 18;
  }
  detail::axis_text(image, title, {left, 24}, 0.55);
  detail::axis_text(image, x_label, {left + w / 2 - 60, size.height - 12});
  return image;
}

/// Bars of scaled importance (percent) per feature, colored by group.
inline cv::Mat importance_plot(const std::vector<double>& scaled,
                               const std::vector<std::string>& groups, const std::string& title,
                               cv::Size size = {1000, 420}) {
  cv::Mat image(size, CV_8UC3, cv::Scalar::all(255));
  const int left = 60, right = 20, top = 36, bottom = 50;
  const int w = size.width - left - right, h = size.height - top - bottom;
  auto group_color = [](const std::string& g) {
    if (g == "rgb") return cv::Scalar(60, 60, 220);
    if (g == "hsv") return cv::Scalar(40, 170, 230);
    if (g == "lab") return cv::Scalar(60, 170, 60);
    if (g == "gabor") return cv::Scalar(180, 120, 60);
    return cv::Scalar(150, 60, 150);
  };
  for (int k = 0; k <= 10; ++k) {
    const int y = top + h - k * h / 10;
    cv::line(image, {left, y}, {left + w, y}, cv::Scalar::all(k % 5 ? 235 : 210), 1);
    detail::axis_text(image, std::to_string(k * 10) + "%", {8, y + 4});
  }
  const std::size_t n = std::max<std::size_t>(1, scaled.size());
  for (std::size_t i = 0; i < scaled.size(); ++i) {
    const int x0 = left + static_cast<int>(i * static_cast<std::size_t>(w) / n);
    const int x1 =
        std::max(x0 + 1, left + static_cast<int>((i + 1) * static_cast<std::size_t>(w) / n) - 1);
    const int y =
        top + h - static_cast<int>(std::lround(std::clamp(scaled[i], 0.0, 100.0) / 100.0 * h));
    cv::rectangle(image, {x0, y}, {x1, top + h}, group_color(i < groups.size() ? groups[i] : ""),
                  cv::FILLED);
  }
  cv::rectangle(image, {left, top}, {left + w, top + h}, cv::Scalar::all(80), 1);
  int legend_x = left;
  for (const char* g : {"rgb", "hsv", "lab", "gabor", "depth"}) {
    cv::rectangle(image, {legend_x, size.height - 22}, {legend_x + 12, size.height - 10},
                  group_color(g), cv::FILLED);
    detail::axis_text(image, g, {legend_x + 16, size.height - 11});
    legend_x += 90;
  }
  detail::axis_text(image, title, {left, 24}, 0.55);
  detail::axis_text(image, "feature (in layout order)", {left + w - 200, size.height - 11});
  return image;
}

}  // namespace handseg
