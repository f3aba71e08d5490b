#pragma once
// An RGB-D frame: color, depth registered to it, and the camera's intrinsics (§1, §2.3).

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "handseg/core/error.hpp"

namespace handseg {

/// A depth value at or below this (0 included) is an invalid measurement (§2.3, §3.1.1).
constexpr std::uint16_t kInvalidDepthMm = 10;

inline bool is_valid_depth(std::uint16_t depth_mm) {
  return depth_mm > kInvalidDepthMm;
}

/// Pinhole intrinsics of the color camera, in pixels. A focal length of 0 means unknown: models
/// that read depth features need it, because their probes reach a metric distance (§3.2.2
/// (3.19)); the grabbers and a session's camera.yml give it. The principal point, when not
/// known, is the image centre.
struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  std::optional<double> cx;
  std::optional<double> cy;

  bool has_focal_length() const { return fx > 0.0 && fy > 0.0; }
  /// (cx, cy), each the centre of an image of `size` where it is not known.
  cv::Point2d principal_point(const cv::Size& size) const {
    return {cx.value_or((size.width - 1) / 2.0), cy.value_or((size.height - 1) / 2.0)};
  }
  /// Square pixels of focal length f (e.g. the Kinect v1's 525 px at 640x480).
  static Intrinsics with_focal_length(double f) {
    Intrinsics i;
    i.fx = i.fy = f;
    return i;
  }
};

/// Color `CV_8UC3` in OpenCV's BGR order, depth `CV_16UC1` in millimetres registered to it.
struct Frame {
  cv::Mat color;
  cv::Mat depth;
  Intrinsics intrinsics;

  int rows() const { return color.rows; }
  int cols() const { return color.cols; }
};

/// Throws `Error` naming `what` (e.g. a file name) when the frame's images are empty, of the
/// wrong type, or of different sizes.
inline void validate(const Frame& frame, const std::string& what = "frame") {
  if (frame.color.empty()) detail::fail(what, ": the color image is empty");
  if (frame.depth.empty()) detail::fail(what, ": the depth image is empty");
  if (frame.color.type() != CV_8UC3)
    detail::fail(what, ": the color image must be 8-bit, 3 channels (CV_8UC3, BGR); got ",
                 cv::typeToString(frame.color.type()));
  if (frame.depth.type() != CV_16UC1)
    detail::fail(what, ": the depth image must be 16-bit, 1 channel (CV_16UC1, millimetres); got ",
                 cv::typeToString(frame.depth.type()));
  if (frame.color.size() != frame.depth.size())
    detail::fail(what, ": color is ", frame.color.cols, "x", frame.color.rows, " but depth is ",
                 frame.depth.cols, "x", frame.depth.rows, " (they must be registered, same size)");
  const Intrinsics& k = frame.intrinsics;
  const bool unknown = k.fx == 0.0 && k.fy == 0.0;
  if (!unknown && !(k.has_focal_length() && k.fx < 1e6 && k.fy < 1e6))
    detail::fail(what, ": the focal length (", k.fx, ", ", k.fy,
                 ") must be positive and finite, or 0 for unknown");
}

}  // namespace handseg
