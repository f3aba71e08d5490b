#pragma once
// Files are written to a temporary name beside the target and renamed into place, so an
// interrupted write never leaves a broken file behind.

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "handseg/core/error.hpp"

namespace handseg {

/// Calls `write(temporary_path)` and renames the result to `path`; removes the temporary on
/// failure. The temporary keeps the target's extension (image writers look at it).
inline void write_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  if (path.has_parent_path() && !fs::is_directory(path.parent_path()))
    detail::fail(path.string(), ": the folder ", path.parent_path().string(), " does not exist");
  fs::path temporary = path;
  temporary.replace_filename("." + path.stem().string() + ".partial" + path.extension().string());
  try {
    write(temporary);
    fs::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

/// Writes bytes atomically.
inline void write_file_atomically(const std::filesystem::path& path, const std::string& bytes) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) detail::fail(path.string(), ": could not write the file");
  });
}

/// Writes an image atomically (format from the extension).
inline void write_image_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    bool written = false;
    try {
      written = cv::imwrite(temporary.string(), image);
    } catch (const cv::Exception& e) {
      detail::fail(path.string(), ": could not write the image: ", e.what());
    }
    if (!written) detail::fail(path.string(), ": could not write the image");
  });
}

}  // namespace handseg
