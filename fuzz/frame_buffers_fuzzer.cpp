// libFuzzer target: frame_from_buffers with the width, height, strides, formats, depth scale,
// alignment and declared size drawn from the input, and the buffers' bytes from the rest of it.
// Each buffer is allocated to exactly the bytes it declares (or its rows need, when it declares
// none: the one thing the function cannot check), so a read past it is an AddressSanitizer error.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/frame_buffers.hpp"

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  std::uint16_t next16() { return static_cast<std::uint16_t>(next() | next() << 8); }
};

// A buffer of `bytes`, `offset` bytes into its allocation (misaligned pointers), filled from the
// input.
struct Buffer {
  std::vector<std::uint8_t> storage;
  const std::uint8_t* data = nullptr;
  Buffer(std::size_t bytes, std::size_t offset, Bytes& in) : storage(bytes + offset) {
    for (std::size_t i = offset; i < storage.size(); ++i) storage[i] = in.next();
    data = storage.data() + offset;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handseg;
  Bytes in{data, size};
  const int width = in.next() % 70, height = in.next() % 70;  // 0 and sizes that differ included
  const int depth_width = in.next() % 8 == 0 ? in.next() % 70 : width;
  const std::uint8_t formats = in.next();
  ColorBuffer c;
  c.width = width;
  c.height = height;
  c.format = static_cast<ColorFormat>(formats % 4);
  const std::size_t channels =
      c.format == ColorFormat::Bgr8 || c.format == ColorFormat::Rgb8 ? 3 : 4;
  DepthBuffer d;
  d.width = depth_width;
  d.height = height;
  d.format = (formats >> 2) % 2 ? DepthFormat::F32Metres : DepthFormat::U16;
  const std::size_t depth_bytes = d.format == DepthFormat::F32Metres ? 4 : 2;
  const double scales[] = {0.001, 0.0001, 0.00025, 0.0, -1.0, 1e300};
  d.metres_per_unit = scales[(formats >> 3) % 6];
  d.registered_to_color = (formats >> 6) % 4 != 0;
  // Strides: 0 (packed), the row, the row plus up to 7 bytes, or shorter than a row.
  auto stride = [&](std::size_t row) -> std::size_t {
    const std::uint8_t s = in.next();
    if (s % 4 == 0) return 0;
    if (s % 4 == 3) return row > 0 ? row - 1 : 0;
    return row + s % 8;
  };
  c.stride_bytes = stride(static_cast<std::size_t>(width) * channels);
  d.stride_bytes = stride(static_cast<std::size_t>(depth_width) * depth_bytes);
  auto needed = [](std::size_t stride, std::size_t row, int rows) {
    const std::size_t s = stride == 0 ? row : stride;
    return rows > 0 ? s * static_cast<std::size_t>(rows - 1) + row : 0;
  };
  const std::size_t color_needed =
      needed(c.stride_bytes, static_cast<std::size_t>(width) * channels, height);
  const std::size_t depth_needed =
      needed(d.stride_bytes, static_cast<std::size_t>(depth_width) * depth_bytes, height);
  // Declared sizes: none, exact, or short (which must be refused, never read past).
  const std::uint8_t sizes = in.next();
  const std::size_t color_bytes = sizes % 3 == 2 && color_needed > 0
                                      ? color_needed - 1 - in.next() % color_needed
                                      : color_needed;
  const std::size_t depth_bytes_given = (sizes >> 2) % 3 == 2 && depth_needed > 0
                                            ? depth_needed - 1 - in.next() % depth_needed
                                            : depth_needed;
  c.size_bytes = sizes % 3 == 0 ? 0 : color_bytes;
  d.size_bytes = (sizes >> 2) % 3 == 0 ? 0 : depth_bytes_given;
  Buffer color_buffer(c.size_bytes == 0 ? color_needed : c.size_bytes, in.next() % 4, in);
  Buffer depth_buffer(d.size_bytes == 0 ? depth_needed : d.size_bytes, in.next() % 4, in);
  c.data = in.next() % 16 == 0 ? nullptr : color_buffer.data;
  d.data = depth_buffer.data;
  Intrinsics k;
  k.fx = k.fy = in.next16() / 16.0;
  try {
    const Frame frame = frame_from_buffers(c, d, k, "fuzzed buffers");
    if (frame.color.type() != CV_8UC3 || frame.depth.type() != CV_16UC1 ||
        frame.color.size() != frame.depth.size() || frame.cols() != width || frame.rows() != height)
      __builtin_trap();  // a frame that breaks the function's promise
  } catch (const Error&) {
  }
  return 0;
}
