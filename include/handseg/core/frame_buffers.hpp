#pragma once
// A Frame from a camera SDK's raw buffers (docs/camera-sdks.md): a pointer, a stride and a pixel
// format for color; a pointer, a stride and units for depth, already registered to the color
// image; the color camera's intrinsics.

#include <cstddef>
#include <string>

#include "handseg/core/frame.hpp"

namespace handseg {

enum class ColorFormat { Bgr8, Rgb8, Bgra8, Rgba8 };

struct ColorBuffer {
  const void* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;  // bytes from one row to the next; 0: rows are packed
  ColorFormat format = ColorFormat::Bgr8;
};

enum class DepthFormat {
  U16,        // unsigned 16-bit units of `metres_per_unit` (1 mm for Kinect, OpenNI2, ZED's U16_MM)
  F32Metres,  // float metres (ZED, ROS 32FC1); NaN, infinity and <= 0 are invalid
};

struct DepthBuffer {
  const void* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;  // 0: rows are packed
  DepthFormat format = DepthFormat::U16;
  double metres_per_unit = 0.001;    // U16 only: the SDK's depth scale (RealSense's depth_scale)
  bool registered_to_color = false;  // true once the SDK has aligned depth to the color camera
};

/// Builds a frame of the buffers. Where their layout is the library's own (Bgr8 color, U16
/// depth in millimetres) the frame views them without copying: keep them alive and unchanged
/// while the frame is used, or clone its images. Otherwise it converts: color to BGR, depth to
/// whole millimetres rounded to nearest, values beyond 65.535 m and invalid ones to 0.
/// Throws `Error` naming `what` for null data, sizes that differ or are not positive, a stride
/// shorter than a row, a depth scale that is not positive, and depth not registered to color.
Frame frame_from_buffers(const ColorBuffer& color, const DepthBuffer& depth, const Intrinsics& intrinsics,
                         const std::string& what = "frame");

/// The color format of an image encoding as ROS's sensor_msgs/Image (ROS 1 and 2) and
/// OpenCV's cv_bridge name them: "bgr8", "rgb8", "bgra8", "rgba8". Throws `Error` naming
/// `what` for any other.
ColorFormat color_format_of_encoding(const std::string& encoding, const std::string& what = "color image");

/// The depth format of an encoding per REP 118: "16UC1" (and "mono16") are millimetres,
/// "32FC1" is metres. Throws `Error` naming `what` for any other.
DepthFormat depth_format_of_encoding(const std::string& encoding, const std::string& what = "depth image");

}  // namespace handseg
