#pragma once
// Pictures a person can judge at a glance: masks tinted on the color image, depth and votes as
// color maps, and image grids.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

/// The color image with `selected` (non-zero) pixels tinted and outlined in `tint` (BGR).
inline cv::Mat tint_overlay(const cv::Mat& color, const cv::Mat& selected,
                            const cv::Scalar& tint = {40, 220, 40}) {
  cv::Mat out = color.clone();
  cv::Mat layer(color.size(), color.type(), tint);
  cv::Mat blended;
  cv::addWeighted(color, 0.45, layer, 0.55, 0.0, blended);
  blended.copyTo(out, selected);
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat binary = selected != 0;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, tint, 1, cv::LINE_AA);
  return out;
}

/// A 0/128/255 mask: skin tinted green, invalid pixels darkened.
inline cv::Mat mask_overlay(const cv::Mat& color, const cv::Mat& mask) {
  cv::Mat out = tint_overlay(color, mask == 128);
  cv::Mat dark = out * 0.35;
  dark.copyTo(out, mask == 0);
  return out;
}

/// Depth in millimetres as a color map (near warm, far cold; invalid black).
inline cv::Mat depth_image(const cv::Mat& depth) {
  double low = 0, high = 0;
  cv::minMaxLoc(depth, &low, &high, nullptr, nullptr, depth > kInvalidDepthMm);
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8U, high > low ? -255.0 / (high - low) : 0.0,
                  high > low ? 255.0 * high / (high - low) : 0.0);
  cv::Mat out;
  cv::applyColorMap(scaled, out, cv::COLORMAP_TURBO);
  out.setTo(cv::Scalar::all(0), depth <= kInvalidDepthMm);
  return out;
}

/// A votes map (0..trees) as a color map.
inline cv::Mat votes_image(const cv::Mat& votes, int trees) {
  cv::Mat scaled, out;
  votes.convertTo(scaled, CV_8U, trees > 0 ? 255.0 / trees : 1.0);
  cv::applyColorMap(scaled, out, cv::COLORMAP_INFERNO);
  return out;
}

/// A caption bar above an image.
inline cv::Mat captioned(const cv::Mat& image, const std::string& caption) {
  const int bar = 22;
  cv::Mat out(image.rows + bar, image.cols, CV_8UC3, cv::Scalar::all(255));
  cv::Mat body = out(cv::Rect(0, bar, image.cols, image.rows));
  if (image.channels() == 1)
    cv::cvtColor(image, body, cv::COLOR_GRAY2BGR);
  else
    image.copyTo(body);
  cv::putText(out, caption, cv::Point(4, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(0), 1,
              cv::LINE_AA);
  return out;
}

/// Images (same size, BGR) in a grid of `columns`, white gaps between.
inline cv::Mat grid(const std::vector<cv::Mat>& images, int columns) {
  if (images.empty()) return {};
  const int w = images[0].cols, h = images[0].rows, gap = 4;
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  const int cols = std::min(columns, static_cast<int>(images.size()));
  cv::Mat out(rows * h + (rows - 1) * gap, cols * w + (cols - 1) * gap, CV_8UC3,
              cv::Scalar::all(255));
  for (std::size_t i = 0; i < images.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    cv::Mat cell;
    cv::resize(images[i], cell, cv::Size(w, h));
    cell.copyTo(out(cv::Rect(c * (w + gap), r * (h + gap), w, h)));
  }
  return out;
}

}  // namespace handseg
