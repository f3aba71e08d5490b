#pragma once
// MjpegAviWriter: `handseg live --video` as an AVI of JPEG frames (MJPG), written here with
// imgcodecs' JPEG encoder rather than through OpenCV's videoio, whose Debian build pulls about a
// hundred more shared libraries into every start of the tool (docs/cli.md).
// The file is written under a temporary name and renamed by close().

#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

namespace handseg::cli {

class MjpegAviWriter {
 public:
  /// Starts `path` (written as PATH.part until close()); frames are `size`, shown at `fps`.
  MjpegAviWriter(const std::filesystem::path& path, cv::Size size, int fps);
  ~MjpegAviWriter();  // without close(): the partial file is removed
  MjpegAviWriter(const MjpegAviWriter&) = delete;
  MjpegAviWriter& operator=(const MjpegAviWriter&) = delete;

  /// Appends a BGR frame of the writer's size.
  void write(const cv::Mat& bgr);
  /// Writes the index and the sizes, and renames the file to its name.
  void close();

 private:
  void put32(std::uint32_t v);
  void patch32(std::streamoff at, std::uint32_t v);

  std::filesystem::path path_, temporary_;
  cv::Size size_;
  std::ofstream out_;
  std::vector<std::uint32_t> offsets_, sizes_;  // each frame's chunk, from the 'movi' tag
  bool closed_ = false;
};

}  // namespace handseg::cli
