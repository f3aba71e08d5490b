#pragma once
// A frame from the fields of ROS image messages (sensor_msgs/Image and CameraInfo's K, ROS 1 and
// 2 alike), free of ROS itself: the node passes its messages' fields, the fuzz target any bytes.

#include <cstddef>
#include <cstdint>
#include <string>

#include "handseg/core/frame.hpp"

namespace handseg::ros1 {

/// The fields of a sensor_msgs/Image the conversion reads.
struct ImageFields {
  std::uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  bool is_bigendian = false;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes of data
};

/// The frame of a color and a registered depth image and the camera's K (row-major 3x3).
/// Throws `Error` naming the topic for an unknown encoding, big-endian depth, a step of 0 or
/// shorter than a row, data shorter than its rows, sizes that differ, and, when `needs_focal`,
/// a K that gives no focal length.
Frame frame_of_messages(const ImageFields& color, const ImageFields& depth, const double (&k)[9],
                        bool needs_focal);

}  // namespace handseg::ros1
