#pragma once
// Reading frames from image files: color PNG/JPEG and 16-bit depth PNG in millimetres.

#include <opencv2/core.hpp>

#include <filesystem>

#include "handseg/core/frame.hpp"

namespace handseg {

/// Reads an image with cv::imread's `flags` (cv::IMREAD_*); throws naming the file and `what`
/// ("color", "depth", ...) when it is missing, empty, truncated (a PNG without its end chunk, a
/// JPEG without its end marker) or cannot be decoded. Decoding stops at OpenCV's pixel limit
/// (the OPENCV_IO_MAX_IMAGE_PIXELS environment variable; the handseg tool sets 2^26).
cv::Mat read_image(const std::filesystem::path& path, int flags, const char* what);

/// Reads a color image (converted to 8-bit BGR) and a depth image (exactly 16-bit, one channel,
/// mm) and validates the pair.
Frame read_frame(const std::filesystem::path& color_path, const std::filesystem::path& depth_path,
                 const Intrinsics& intrinsics = {});

/// Reads a 16-bit single-channel depth image in millimetres; anything else is an error naming it.
cv::Mat read_depth_image(const std::filesystem::path& path);

}  // namespace handseg
