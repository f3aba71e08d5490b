#pragma once
// Files are written to a unique temporary beside the target, flushed to the disk and renamed into
// place, so an interrupted, failed or concurrent write never leaves a broken or mixed file.

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>

namespace handseg {

/// Writes `bytes` to `path`: into a temporary `.NAME.partial-XXXXXX` beside it (created
/// exclusively, never through a link), flushed (fsync), renamed onto `path` (a link there is
/// replaced, not followed), and the folder flushed. On any error the temporary is removed and
/// the error names `path` and the reason (e.g. "No space left on device"); the old file, if
/// any, is untouched. A writer killed mid-write leaves its hidden temporary behind, never a
/// partial `path`; the next write of `path` removes such temporaries once they are an hour old.
void write_file_atomically(const std::filesystem::path& path, const std::string& bytes);

/// Encodes `image` in the format of `path`'s extension (.png, .jpg, ...) and writes it atomically.
void write_image_atomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace handseg
