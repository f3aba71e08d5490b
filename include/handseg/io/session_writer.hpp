#pragma once
// Writes a data-set session folder (docs/dataset.md) frame by frame: the camera file, the
// reference frame without the hand, then numbered frames. Every file is written under a
// temporary name and renamed, so an interrupted capture leaves only whole files.

#include <filesystem>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

class SessionWriter {
 public:
  /// Creates `folder` (and `folder/frames`). Throws when it already holds a session and
  /// `overwrite` is false, so a capture never mixes with an older one.
  explicit SessionWriter(std::filesystem::path folder, bool overwrite = false);

  /// The reference frame; `extra_depth_captures` become reference_depth_1.png, ... Writes the
  /// camera file from the frame's intrinsics.
  void write_reference(const Frame& reference,
                       const std::vector<cv::Mat>& extra_depth_captures = {});

  /// Appends a frame and returns its id ("000004"); the mask (0/128/255) is optional.
  std::string write_frame(const Frame& frame, const std::vector<cv::Mat>& extra_depth_captures = {},
                          const cv::Mat& mask = cv::Mat());

  const std::filesystem::path& folder() const { return folder_; }
  int frames_written() const { return frames_; }

 private:
  std::filesystem::path folder_;
  int frames_ = 0;
};

}  // namespace handseg
