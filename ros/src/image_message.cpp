// Image messages' fields to a frame, checked where they enter.

#include "image_message.hpp"

#include "handseg/core/error.hpp"
#include "handseg/core/frame_buffers.hpp"

namespace handseg::ros1 {
namespace {

void check_layout(const ImageFields& image, const char* topic) {
  if (image.is_bigendian && image.encoding != "bgr8" && image.encoding != "rgb8" &&
      image.encoding != "bgra8" && image.encoding != "rgba8")
    detail::fail(topic, ": big-endian ", image.encoding, " depth is not supported");
  if (image.step == 0 && image.width > 0)
    detail::fail(topic,
                 ": the image's step is 0 (bytes from one row to the next; at least width * bytes "
                 "per pixel)");
  if (image.size < static_cast<std::size_t>(image.step) * image.height)
    detail::fail(topic, ": the image holds ", image.size, " bytes, less than ", image.height,
                 " rows of ", image.step);
  if (image.width > static_cast<std::uint32_t>(kMaxBufferSide) ||
      image.height > static_cast<std::uint32_t>(kMaxBufferSide))
    detail::fail(topic, ": the image's size ", image.width, "x", image.height, " exceeds ",
                 kMaxBufferSide, " pixels a side");
}

}  // namespace

Frame frame_of_messages(const ImageFields& color, const ImageFields& depth, const double (&k)[9],
                        bool needs_focal) {
  check_layout(color, "color");
  check_layout(depth, "depth");
  ColorBuffer c;
  c.data = color.data;
  c.width = static_cast<int>(color.width);
  c.height = static_cast<int>(color.height);
  c.stride_bytes = color.step;
  c.format = color_format_of_encoding(color.encoding, "color");
  c.size_bytes = color.size;
  DepthBuffer d;
  d.data = depth.data;
  d.width = static_cast<int>(depth.width);
  d.height = static_cast<int>(depth.height);
  d.stride_bytes = depth.step;
  d.format = depth_format_of_encoding(depth.encoding, "depth");
  d.registered_to_color = true;  // the topics must be registered (docs/ros.md)
  d.size_bytes = depth.size;
  Intrinsics intrinsics;  // K = [fx 0 cx; 0 fy cy; 0 0 1]
  intrinsics.fx = k[0];
  intrinsics.fy = k[4];
  intrinsics.cx = k[2];
  intrinsics.cy = k[5];
  if (needs_focal && !intrinsics.has_focal_length())
    detail::fail("camera_info: K gives no focal length (fx ", intrinsics.fx, ", fy ", intrinsics.fy,
                 "), and the model's depth features need it: publish the camera's calibration in "
                 "camera_info K");
  return frame_from_buffers(c, d, intrinsics, "color + depth");
}

}  // namespace handseg::ros1
