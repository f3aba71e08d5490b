#pragma once
// Reading frames from image files: color PNG/JPEG and 16-bit depth PNG in millimetres.

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"

namespace handseg {

/// Reads an image with the given flags; throws naming the file when it is missing or unreadable.
inline cv::Mat read_image(const std::filesystem::path& path, int flags, const char* what) {
  if (!std::filesystem::exists(path)) detail::fail(path.string(), ": the ", what, " file does not exist");
  cv::Mat image;
  try {
    image = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    detail::fail(path.string(), ": cannot read the ", what, " image: ", e.what());
  }
  if (image.empty()) detail::fail(path.string(), ": cannot read the ", what, " image (not an image, or corrupt)");
  return image;
}

/// Reads a color image (BGR, 8-bit) and a depth image (16-bit, mm) and validates the pair.
inline Frame read_frame(const std::filesystem::path& color_path, const std::filesystem::path& depth_path,
                        const Intrinsics& intrinsics = {}) {
  Frame frame;
  frame.color = read_image(color_path, cv::IMREAD_COLOR, "color");
  frame.depth = read_image(depth_path, cv::IMREAD_ANYDEPTH, "depth");
  if (frame.depth.type() != CV_16UC1)
    detail::fail(depth_path.string(), ": the depth image must be a 16-bit single-channel PNG in millimetres; got ",
                 cv::typeToString(frame.depth.type()));
  frame.intrinsics = intrinsics;
  validate(frame, color_path.string() + " + " + depth_path.string());
  return frame;
}

}  // namespace handseg
