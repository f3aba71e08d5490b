// RoI extraction (§3.4).

#include "handseg/segment/roi.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/io/dataset.hpp"
#include "segment/hand_pixel_roi.hpp"

namespace handseg {
namespace {

struct SkinPixel {
  int x, y;
  double depth_m;
};

struct StepResult {
  cv::Point2d centroid;
  double radius = 0;
};

// Step 1 of §3.4 on a set of skin pixels (right hand, arm entering from the bottom right).
std::optional<StepResult> step(const std::vector<SkinPixel>& skin, double focal, double half_side) {
  if (skin.empty()) return std::nullopt;
  int bottom = -1;
  double depth_sum = 0;
  for (const auto& p : skin) {
    bottom = std::max(bottom, p.y);
    depth_sum += p.depth_m;
  }
  double column_sum = 0;
  int in_row = 0;
  for (const auto& p : skin)
    if (p.y == bottom) {
      column_sum += p.x;
      ++in_row;
    }
  const cv::Point2d start(column_sum / in_row, bottom);
  cv::Point2d end = start;
  double farthest = -1;
  for (const auto& p : skin) {
    const double d = std::hypot(p.x - start.x, p.y - start.y);
    if (d > farthest) {
      farthest = d;
      end = cv::Point2d(p.x, p.y);
    }
  }
  StepResult r;
  r.radius = half_side * focal / (depth_sum / static_cast<double>(skin.size()));
  const double length = std::hypot(end.x - start.x, end.y - start.y);
  // The end point lies 0.1 r inside the circle: centroid = x_end - 0.9 r (x_end - x_start) / |..|.
  r.centroid = length > 0 ? end - 0.9 * r.radius * (end - start) / length : end;
  return r;
}

}  // namespace

namespace detail {

std::optional<Roi> roi_from_hand_pixels(const cv::Mat& hand, cv::Point offset, const cv::Mat& depth,
                                        double focal, const RoiParameters& p) {
  const bool mirror = p.hand == Handedness::Left;
  const int w = depth.cols;
  std::vector<SkinPixel> skin;
  for (int r = 0; r < hand.rows; ++r) {
    const std::uint8_t* m = hand.ptr<std::uint8_t>(r);
    const int y = offset.y + r;
    const std::uint16_t* z = depth.ptr<std::uint16_t>(y);
    for (int c = 0; c < hand.cols; ++c) {
      const int x = offset.x + c;
      if (m[c] != 0 && is_valid_depth(z[x]))
        skin.push_back({mirror ? w - 1 - x : x, y, z[x] / 1000.0});
    }
  }
  const auto first = step(skin, focal, p.half_side_m);
  if (!first) return std::nullopt;
  // Step 2: the skin pixels in the rectangle from the origin to centroid + r (1, 1).
  std::vector<SkinPixel> inside;
  const cv::Point2d corner = first->centroid + cv::Point2d(first->radius, first->radius);
  for (const auto& s : skin)
    if (s.x <= corner.x && s.y <= corner.y) inside.push_back(s);
  const auto second = inside.empty() ? first : step(inside, focal, p.half_side_m);
  // Step 3: the square around centroid_2, moved up / left for the top-most and left-most skin
  // pixel.
  double left = second->centroid.x - second->radius, top = second->centroid.y - second->radius;
  const double side = 2 * second->radius;
  int top_most = depth.rows, left_most = w;
  for (const auto& s : skin) {
    top_most = std::min(top_most, s.y);
    left_most = std::min(left_most, s.x);
  }
  if (top_most < top) top = top_most;
  if (left_most < left) left = left_most;
  Roi roi;
  roi.radius_px = second->radius;
  roi.centre = second->centroid;
  cv::Rect rect(static_cast<int>(std::floor(left)), static_cast<int>(std::floor(top)),
                static_cast<int>(std::ceil(side)), static_cast<int>(std::ceil(side)));
  if (mirror) {
    rect.x = w - rect.x - rect.width;
    roi.centre.x = w - 1 - roi.centre.x;
  }
  roi.rect = rect & cv::Rect(0, 0, depth.cols, depth.rows);
  return roi;
}

}  // namespace detail

std::optional<Roi> roi_from_mask(const cv::Mat& mask, const cv::Mat& depth, double focal,
                                 const RoiParameters& p) {
  if (mask.type() != CV_8UC1 || depth.type() != CV_16UC1 || mask.size() != depth.size())
    detail::fail("RoI: the mask must be CV_8U and the depth CV_16U of the same size");
  // Only the box of the skin pixels is read (a hand's box is a small part of a frame).
  const cv::Mat skin = mask == mask_value::skin;
  const cv::Rect box = cv::boundingRect(skin);
  return detail::roi_from_hand_pixels(skin(box), box.tl(), depth, focal, p);
}

}  // namespace handseg
