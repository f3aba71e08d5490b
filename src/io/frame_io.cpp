// Reading images and frames (io/frame_io.hpp).

#include "handseg/io/frame_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <vector>

#include "handseg/core/error.hpp"

namespace handseg {

namespace {

bool starts_with(const std::vector<std::uint8_t>& bytes, const char* magic, std::size_t n) {
  return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

// A PNG ends with its IEND chunk and a JPEG with its end-of-image marker (some writers pad a
// few bytes after it): a file cut short lacks them, and OpenCV would decode what is there.
bool looks_truncated(const std::vector<std::uint8_t>& bytes) {
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8)) {
    static const std::uint8_t iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    return bytes.size() < 8 + 12 || std::memcmp(bytes.data() + bytes.size() - 12, iend, 12) != 0;
  }
  if (starts_with(bytes, "\xFF\xD8\xFF", 3)) {
    const std::size_t from = bytes.size() > 64 ? bytes.size() - 64 : 2;
    for (std::size_t i = bytes.size() - 1; i > from; --i)
      if (bytes[i - 1] == 0xFF && bytes[i] == 0xD9) return false;
    return true;
  }
  return false;
}

}  // namespace

cv::Mat read_image(const std::filesystem::path& path, int flags, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    detail::fail(path.string(), ": the ", what, " file does not exist");
  if (std::filesystem::is_directory(path, ec))
    detail::fail(path.string(), ": is a folder, not a ", what, " image");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) detail::fail(path.string(), ": cannot open the ", what, " image");
  const std::streamoff size = in.tellg();
  // Camera images are a few megabytes; larger files are refused before they are read.
  constexpr std::streamoff kMaxBytes = std::streamoff{1} << 30;
  if (size <= 0) detail::fail(path.string(), ": the ", what, " image file is empty");
  if (size > kMaxBytes)
    detail::fail(path.string(), ": the ", what, " image file is larger than 1 GiB");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
    detail::fail(path.string(), ": cannot read the ", what, " image");
  if (looks_truncated(bytes))
    detail::fail(path.string(), ": the ", what, " image is truncated or damaged (no end marker)");
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    detail::fail(path.string(), ": cannot decode the ", what, " image: ", e.what());
  }
  if (image.empty())
    detail::fail(path.string(), ": cannot decode the ", what,
                 " image (not an image, damaged, or more pixels than "
                 "OPENCV_IO_MAX_IMAGE_PIXELS allows)");
  return image;
}

cv::Mat read_depth_image(const std::filesystem::path& path) {
  cv::Mat depth = read_image(path, cv::IMREAD_UNCHANGED, "depth");
  if (depth.type() != CV_16UC1)
    detail::fail(path.string(),
                 ": the depth image must be 16-bit with one channel (millimetres); got ",
                 cv::typeToString(depth.type()));
  return depth;
}

// The color image as 8-bit BGR. A grayscale image is refused (the color features would read
// gray as color and segment nothing right); 16 bits a channel are scaled to 8, alpha dropped.
cv::Mat read_color_image(const std::filesystem::path& path) {
  cv::Mat image = read_image(path, cv::IMREAD_ANYCOLOR | cv::IMREAD_ANYDEPTH, "color");
  if (image.channels() == 1)
    detail::fail(
        path.string(),
        ": the color image is grayscale (one channel); the color features need a color image");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  if (image.depth() != CV_8U)
    detail::fail(path.string(), ": the color image must have 8 or 16 bits a channel; got ",
                 cv::typeToString(image.type()));
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

Frame read_frame(const std::filesystem::path& color_path, const std::filesystem::path& depth_path,
                 const Intrinsics& intrinsics) {
  Frame frame;
  frame.color = read_color_image(color_path);
  frame.depth = read_depth_image(depth_path);
  frame.intrinsics = intrinsics;
  validate(frame, color_path.string() + " + " + depth_path.string());
  return frame;
}

}  // namespace handseg
