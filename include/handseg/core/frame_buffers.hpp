#pragma once
// A Frame from a camera SDK's raw buffers (docs/camera-sdks.md): a pointer, a stride and a pixel
// format for color; a pointer, a stride and units for depth, already registered to the color
// image; the color camera's intrinsics.

#include <cstddef>
#include <string>

#include "handseg/core/frame.hpp"

namespace handseg {

enum class ColorFormat { Bgr8, Rgb8, Bgra8, Rgba8 };

/// The largest width or height a buffer may declare: a wrong size read from a message or SDK
/// is an error, not gigabytes allocated.
constexpr int kMaxBufferSide = 16384;

struct ColorBuffer {
  const void* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;  // bytes from one row to the next; 0: rows are packed
  ColorFormat format = ColorFormat::Bgr8;
  std::size_t size_bytes = 0;  // the bytes `data` holds, checked against the rows; 0: unknown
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
  std::size_t size_bytes = 0;        // the bytes `data` holds, checked against the rows; 0: unknown
};

/// Builds a frame of the buffers. Where their layout is the library's own (Bgr8 color, U16
/// depth in millimetres, 2-byte aligned with an even stride) the frame views them without
/// copying: keep them alive and unchanged while the frame is used, or clone its images.
/// Otherwise it converts: color to BGR, depth to whole millimetres rounded to nearest, values
/// beyond 65.535 m and invalid ones to 0; any alignment and stride is read byte-wise.
/// Throws `Error` naming `what` and the buffer for null data, sizes that differ, are not
/// positive or exceed kMaxBufferSide, a stride shorter than a row, rows that do not fit a given
/// `size_bytes`, a depth scale that is not positive, depth not registered to color, and memory
/// that cannot be had. What cannot be checked: the rows of a buffer whose `size_bytes` is 0
/// must really be there (a width that does not match the buffer reads past its end).
Frame frame_from_buffers(const ColorBuffer& color, const DepthBuffer& depth,
                         const Intrinsics& intrinsics, const std::string& what = "frame");

/// The color format of an image encoding as ROS's sensor_msgs/Image (ROS 1 and 2) and
/// OpenCV's cv_bridge name them: "bgr8", "rgb8", "bgra8", "rgba8". Throws `Error` naming
/// `what` for any other.
ColorFormat color_format_of_encoding(const std::string& encoding,
                                     const std::string& what = "color image");

/// The depth format of an encoding per REP 118: "16UC1" (and "mono16") are millimetres,
/// "32FC1" is metres. Throws `Error` naming `what` for any other.
DepthFormat depth_format_of_encoding(const std::string& encoding,
                                     const std::string& what = "depth image");

}  // namespace handseg
