#pragma once
// OpenNI2 cameras (Kinect v1, Asus Xtion, PrimeSense Carmine, Orbbec) and .oni recordings.
// Part of the optional component `handseg::openni2` (find_package(handseg COMPONENTS openni2)),
// built when libopenni2-dev is installed. docs/cameras.md explains the set-up.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handseg/camera/grabber.hpp"

namespace handseg {

struct OpenNI2Options {
  /// A device URI (see `OpenNI2Grabber::device_uris()`), a path to an .oni recording, or empty
  /// for the first camera found.
  std::string uri;
  /// Live cameras: the mode of both streams (the thesis's Kinect mode by default).
  int width = 640;
  int height = 480;
  int fps = 30;
  /// Live cameras: OpenNI mirrors by default on many devices; the method wants the true view.
  bool mirror = false;
  /// Live cameras: depth registered to color by the device (IMAGE_REGISTRATION_DEPTH_TO_COLOR),
  /// where it supports it; else the frames come unregistered and `notes()` says so.
  bool register_depth = true;
  /// Recordings: the largest gap between a color and a depth timestamp paired into one frame.
  std::int64_t max_pair_gap_us = 20000;
  /// Recordings: override what the file says about mirroring and registration (nothing = what
  /// the recording's own properties say; see read_oni_recording_info()). A mirrored recording
  /// is flipped back unless `mirror` is set.
  std::optional<bool> recording_mirrored;
  std::optional<bool> recording_registered;
};

class OpenNI2Grabber : public Grabber {
 public:
  /// Opens the device or recording and starts both streams. Throws `Error` when there is no
  /// camera, the file is missing or not a recording, or a stream is absent.
  explicit OpenNI2Grabber(const OpenNI2Options& options = {});
  ~OpenNI2Grabber() override;
  OpenNI2Grabber(const OpenNI2Grabber&) = delete;
  OpenNI2Grabber& operator=(const OpenNI2Grabber&) = delete;

  std::optional<GrabbedFrame> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) override;
  std::optional<std::int64_t> frame_count() const override;
  /// Recordings only. Debian's OpenNI2 2.2 crashes in its own seek (a pointer to a dead stack
  /// value in the file player), so this re-opens the recording and reads forward.
  void seek(std::int64_t index) override;
  bool is_live() const override;
  std::string description() const override;

  /// Whether depth is registered to color in the frames this grabber gives.
  bool depth_registered() const;
  /// What was assumed or could not be set (registration unsupported, mirroring taken from the
  /// recording, intrinsics from the default focal length...), for the caller to log.
  std::vector<std::string> notes() const;

  /// Records both streams to an .oni file from now on (OpenNI2's Recorder, lossless): it returns
  /// once the recorder runs, and the streams start at the first next(), so a recording started
  /// before that holds every frame from the first. The file is written under a temporary name
  /// and renamed by `stop_recording()` or the destructor.
  void start_recording(const std::filesystem::path& oni_file);
  void stop_recording();

  /// URIs of the cameras OpenNI2 finds now (empty without one).
  static std::vector<std::string> device_uris();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handseg
