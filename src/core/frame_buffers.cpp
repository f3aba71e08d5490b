// frame_from_buffers: camera SDK buffers to the library's BGR + millimetre frame.

#include "handseg/core/frame_buffers.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <limits>

namespace handseg {
namespace {

// The stride of a buffer's rows, checked against its row and, when given, its size in bytes.
std::size_t checked_stride(std::size_t stride, int width, int height, std::size_t size_bytes,
                           std::size_t pixel_bytes, const std::string& what, const char* image) {
  const std::size_t row = static_cast<std::size_t>(width) * pixel_bytes;
  if (stride == 0) stride = row;
  if (stride < row)
    detail::fail(what, ": the ", image, " stride of ", stride, " bytes is shorter than a row (",
                 width, " pixels of ", pixel_bytes, " bytes)");
  const std::size_t needed = stride * static_cast<std::size_t>(height - 1) + row;
  if (size_bytes != 0 && size_bytes < needed)
    detail::fail(what, ": the ", image, " buffer holds ", size_bytes, " bytes, but ", height,
                 " rows of ", width, " pixels at a stride of ", stride, " bytes need ", needed);
  return stride;
}

// One value of a row of any alignment.
template <class T>
T load(const unsigned char* row, int x) {
  T value;
  std::memcpy(&value, row + static_cast<std::size_t>(x) * sizeof(T), sizeof(T));
  return value;
}

// Whole millimetres of a depth in metres; 0 (invalid) for NaN, infinity, <= 0 and beyond 16 bits.
std::uint16_t millimetres(double metres) {
  if (!(metres > 0.0) || !std::isfinite(metres)) return 0;
  const double mm = std::round(metres * 1000.0);
  return mm > std::numeric_limits<std::uint16_t>::max() ? 0 : static_cast<std::uint16_t>(mm);
}

cv::Mat bgr_of(const ColorBuffer& c, const std::string& what) {
  const int channels = c.format == ColorFormat::Bgr8 || c.format == ColorFormat::Rgb8 ? 3 : 4;
  const std::size_t stride = checked_stride(c.stride_bytes, c.width, c.height, c.size_bytes,
                                            static_cast<std::size_t>(channels), what, "color");
  const cv::Mat view(c.height, c.width, CV_8UC(channels), const_cast<void*>(c.data), stride);
  cv::Mat bgr;
  switch (c.format) {
    case ColorFormat::Bgr8:
      return view;  // the library's layout: no copy
    case ColorFormat::Rgb8:
      cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
      break;
    case ColorFormat::Bgra8:
      cv::cvtColor(view, bgr, cv::COLOR_BGRA2BGR);
      break;
    case ColorFormat::Rgba8:
      cv::cvtColor(view, bgr, cv::COLOR_RGBA2BGR);
      break;
  }
  return bgr;
}

cv::Mat millimetres_of(const DepthBuffer& d, const std::string& what) {
  const auto* bytes = static_cast<const unsigned char*>(d.data);
  if (d.format == DepthFormat::F32Metres) {
    const std::size_t stride = checked_stride(d.stride_bytes, d.width, d.height, d.size_bytes,
                                              sizeof(float), what, "depth");
    cv::Mat mm(d.height, d.width, CV_16UC1);
    for (int y = 0; y < d.height; ++y) {
      const unsigned char* row = bytes + static_cast<std::size_t>(y) * stride;
      auto* out = mm.ptr<std::uint16_t>(y);
      for (int x = 0; x < d.width; ++x)
        out[x] = millimetres(static_cast<double>(load<float>(row, x)));
    }
    return mm;
  }
  if (!(d.metres_per_unit > 0.0) || !std::isfinite(d.metres_per_unit))
    detail::fail(what, ": the depth scale must be a positive number of metres per unit; got ",
                 d.metres_per_unit);
  const std::size_t stride = checked_stride(d.stride_bytes, d.width, d.height, d.size_bytes,
                                            sizeof(std::uint16_t), what, "depth");
  // Millimetres already: no copy where OpenCV can view the rows (2-byte aligned, an even
  // stride). SDKs hand the scale over as a float (RealSense's 0.001f is 0.0010000000475), which
  // converts every 16-bit value to the same millimetres.
  const bool millimetre_units = std::abs(d.metres_per_unit - 0.001) < 1e-9;
  const bool viewable = reinterpret_cast<std::uintptr_t>(d.data) % alignof(std::uint16_t) == 0 &&
                        stride % sizeof(std::uint16_t) == 0;
  if (millimetre_units && viewable)
    return cv::Mat(d.height, d.width, CV_16UC1, const_cast<void*>(d.data), stride);
  cv::Mat mm(d.height, d.width, CV_16UC1);
  for (int y = 0; y < d.height; ++y) {
    const unsigned char* row = bytes + static_cast<std::size_t>(y) * stride;
    auto* out = mm.ptr<std::uint16_t>(y);
    for (int x = 0; x < d.width; ++x) {
      const std::uint16_t v = load<std::uint16_t>(row, x);
      out[x] = millimetre_units ? v : v == 0 ? 0 : millimetres(v * d.metres_per_unit);
    }
  }
  return mm;
}

}  // namespace

Frame frame_from_buffers(const ColorBuffer& color, const DepthBuffer& depth,
                         const Intrinsics& intrinsics, const std::string& what) {
  if (color.data == nullptr) detail::fail(what, ": the color buffer is null");
  if (depth.data == nullptr) detail::fail(what, ": the depth buffer is null");
  if (color.width <= 0 || color.height <= 0)
    detail::fail(what, ": the color image's size ", color.width, "x", color.height,
                 " is not positive");
  if (color.width > kMaxBufferSide || color.height > kMaxBufferSide)
    detail::fail(what, ": the frame's size ", color.width, "x", color.height, " exceeds ",
                 kMaxBufferSide, " pixels a side");
  if (depth.width != color.width || depth.height != color.height)
    detail::fail(what, ": color is ", color.width, "x", color.height, " but depth is ", depth.width,
                 "x", depth.height, " (depth must be registered to the color image, same size)");
  if (!depth.registered_to_color)
    detail::fail(
        what,
        ": the depth is not registered to the color image; align it to the color camera first "
        "(RealSense rs2::align, Azure Kinect's transformation, OAK-D's setDepthAlign; "
        "docs/camera-sdks.md) "
        "and set registered_to_color");
  Frame frame;
  try {
    frame.color = bgr_of(color, what);
    frame.depth = millimetres_of(depth, what);
  } catch (const cv::Exception& e) {  // the header promises handseg::Error
    detail::fail(what, ": converting the ", color.width, "x", color.height,
                 " buffers failed: ", e.err);
  } catch (const std::bad_alloc&) {
    detail::fail(what, ": out of memory for a ", color.width, "x", color.height, " frame");
  }
  frame.intrinsics = intrinsics;
  validate(frame, what);
  return frame;
}

ColorFormat color_format_of_encoding(const std::string& encoding, const std::string& what) {
  if (encoding == "bgr8") return ColorFormat::Bgr8;
  if (encoding == "rgb8") return ColorFormat::Rgb8;
  if (encoding == "bgra8") return ColorFormat::Bgra8;
  if (encoding == "rgba8") return ColorFormat::Rgba8;
  detail::fail(what, ": the encoding '", encoding,
               "' is not a color image of 8-bit channels (bgr8, rgb8, bgra8, rgba8)");
}

DepthFormat depth_format_of_encoding(const std::string& encoding, const std::string& what) {
  if (encoding == "16UC1" || encoding == "mono16") return DepthFormat::U16;
  if (encoding == "32FC1") return DepthFormat::F32Metres;
  detail::fail(what, ": the encoding '", encoding,
               "' is not a depth image (16UC1 millimetres or 32FC1 metres, REP 118)");
}

}  // namespace handseg
