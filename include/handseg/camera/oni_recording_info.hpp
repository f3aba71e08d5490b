#pragma once
// What an OpenNI recording (.oni) says about itself in its own property records, read without
// OpenNI. Needed because OpenNI2 2.2 reports OpenNI 1.x recordings of a Kinect as unregistered
// and unmirrored although the camera registered depth to color and mirrored both images: the
// camera-level properties ("AlternativeViewPoint", "Mirror") are in the file, but OpenNI2 only
// maps its own ("xnMirror", registration off).

#include <cstddef>
#include <filesystem>
#include <optional>

namespace handseg {

struct OniRecordingInfo {
  std::optional<bool> depth_registered;  // a stream recorded with AlternativeViewPoint = 1
  std::optional<bool> mirrored;          // a stream recorded with Mirror = 1
};

/// Reads the property records of `path`. Throws naming the file when it cannot be read or is
/// not an OpenNI recording; fields stay empty when the file does not record them.
OniRecordingInfo read_oni_recording_info(const std::filesystem::path& path);

/// How many streams of the recording being written at `path` have begun their data (its
/// "node data begin" records, which OpenNI2's recorder writes for every stream when it has
/// started); 0 for a file that is missing or still empty.
std::size_t oni_streams_begun(const std::filesystem::path& path);

}  // namespace handseg
