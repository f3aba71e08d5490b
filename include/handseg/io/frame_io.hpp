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

/// Reads a color image (8-bit BGR; 16 bits a channel scaled to 8, alpha dropped, grayscale
/// refused) and a depth image (exactly 16-bit, one channel, mm) and validates the pair.
Frame read_frame(const std::filesystem::path& color_path, const std::filesystem::path& depth_path,
                 const Intrinsics& intrinsics = {});

/// Reads a color image as 8-bit BGR: 16 bits a channel are scaled to 8 and alpha dropped; a
/// grayscale image is an error naming it (the color features need color).
cv::Mat read_color_image(const std::filesystem::path& path);

/// Reads a 16-bit single-channel depth image in millimetres; anything else is an error naming it.
cv::Mat read_depth_image(const std::filesystem::path& path);

}  // namespace handseg
