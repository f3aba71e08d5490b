#pragma once
// Data-set folders (docs/dataset.md): sessions, each with a camera file, an optional reference
// frame without the hand, and frames with optional masks (0 invalid, 128 skin, 255 non-skin).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

namespace mask_value {
constexpr std::uint8_t invalid = 0;
constexpr std::uint8_t skin = 128;
constexpr std::uint8_t non_skin = 255;
}  // namespace mask_value

/// Throws naming `what` unless `mask` is CV_8U of `size` holding only 0, 128 and 255.
void validate_mask(const cv::Mat& mask, const cv::Size& size, const std::string& what);

/// One session folder.
struct Session {
  std::filesystem::path folder;
  std::string name;
  Intrinsics intrinsics;
  std::vector<std::string> frames;  // frame ids ("000003"), sorted

  /// Whether the session has a reference frame (optional: only reference labeling needs it).
  bool has_reference() const;
  std::filesystem::path reference_color() const { return folder / "reference_color.png"; }
  std::filesystem::path reference_depth(int capture = 0) const;
  /// NNNNNN_color.png, or NNNNNN_color.jpg where only that exists.
  std::filesystem::path color(const std::string& id) const;
  std::filesystem::path depth(const std::string& id, int capture = 0) const;
  std::filesystem::path mask(const std::string& id) const {
    return folder / "frames" / (id + "_mask.png");
  }
  std::filesystem::path label(const std::string& id) const {
    return folder / "frames" / (id + "_label.png");
  }
  bool has_mask(const std::string& id) const { return std::filesystem::exists(mask(id)); }

  /// The reference frame; with `average_captures`, depth averaged over the valid measurements
  /// of every capture (reference_depth.png, reference_depth_1.png, ...).
  Frame read_reference(bool average_captures = false) const;
  Frame read_frame(const std::string& id, bool average_captures = false) const;
  /// The frame's depth alone (averaged over its captures when asked).
  cv::Mat read_depth(const std::string& id, bool average_captures = false) const;
  /// The frame's mask (`_mask.png`), its values validated; compare its size with the frame's.
  cv::Mat read_mask(const std::string& id) const;
  /// The label written by `handseg label` (`_label.png`).
  cv::Mat read_label(const std::string& id) const;
};

/// Reads one session folder; throws naming the file that is missing or inconsistent.
Session open_session(const std::filesystem::path& folder);
/// The same with the camera's intrinsics given: camera.yml, if there is one, is not read.
Session open_session(const std::filesystem::path& folder, const Intrinsics& intrinsics);

/// The sessions of a data set: the folder itself when it is a session, else its sub-folders
/// that are sessions, sorted by name. Throws when there is none.
std::vector<Session> open_dataset(const std::filesystem::path& folder);

/// Reads a camera file: fx and fy (positive), cx and cy (optional), depth_unit_mm (1 if given);
/// throws naming the file and the field for anything else.
Intrinsics read_camera_file(const std::filesystem::path& path);

/// Writes the camera file (intrinsics, depth unit).
void write_camera_file(const std::filesystem::path& session_folder, const Intrinsics& intrinsics);

/// Splits sessions into training and verification (every session whole, so no scene is in
/// both): a seeded shuffle, `verification_fraction` of them (at least one when there are two).
void split_sessions(const std::vector<Session>& sessions, double verification_fraction,
                    std::uint64_t seed, std::vector<Session>& training,
                    std::vector<Session>& verification);

/// Mean over the valid (> 10 mm) measurements of several depth captures; 0 where none is valid.
cv::Mat average_valid_depth(const std::vector<cv::Mat>& captures);

}  // namespace handseg
