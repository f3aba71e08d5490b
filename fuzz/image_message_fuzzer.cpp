// libFuzzer target: the ROS node's message-to-frame conversion (its ROS-free part,
// ros/src/image_message.hpp) on any message fields: sizes, steps, encodings, endianness, K and
// data of any length, as a publisher on the network may send them.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/error.hpp"
#include "image_message.hpp"

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  std::uint32_t next32() {
    return static_cast<std::uint32_t>(next() | next() << 8 | next() << 16 | next() << 24);
  }
};

const char* const kEncodings[] = {"bgr8",   "rgb8",  "bgra8", "rgba8", "16UC1",
                                  "mono16", "32FC1", "mono8", "",      "8UC3"};

// A message's fields: small sizes mostly, any 32-bit value sometimes; its data owned by `storage`.
handseg::ros1::ImageFields message(Bytes& in, std::vector<std::uint8_t>& storage) {
  handseg::ros1::ImageFields m;
  const std::uint8_t shape = in.next();
  m.width = shape % 8 == 0 ? in.next32() : in.next() % 40;
  m.height = shape % 8 == 1 ? in.next32() : in.next() % 40;
  m.step = shape % 8 == 2     ? in.next32()
           : (shape >> 3) % 2 ? in.next() % 200
                              : m.width * (in.next() % 5);
  m.encoding = kEncodings[in.next() % 10];
  m.is_bigendian = in.next() % 8 == 0;
  // At most 1 MiB of data, whatever the fields say (a publisher's message holds what it holds).
  const std::size_t declared = std::size_t{m.step} * (m.height % 41);
  storage.resize(in.next() % 2 ? static_cast<std::size_t>(in.next()) * 37
                               : std::min<std::size_t>(declared, 1u << 20));
  for (auto& b : storage) b = in.next();
  m.data = storage.data();
  m.size = storage.size();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  std::vector<std::uint8_t> color_data, depth_data;
  const handseg::ros1::ImageFields color = message(in, color_data), depth = message(in, depth_data);
  double k[9] = {};
  for (double& v : k) v = static_cast<double>(static_cast<std::int32_t>(in.next32())) / 1024.0;
  try {
    (void)handseg::ros1::frame_of_messages(color, depth, k, in.next() % 2 == 0);
  } catch (const handseg::Error&) {
  }
  return 0;
}
