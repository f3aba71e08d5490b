#pragma once
// Kinect v1 cameras through libfreenect, without OpenNI2's driver. Part of the optional
// component `handseg::freenect` (find_package(handseg COMPONENTS freenect)), built when
// libfreenect-dev is installed. docs/cameras.md explains the set-up.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handseg/camera/grabber.hpp"

namespace handseg {

enum class FreenectDepth {
  Auto,        // Registered, or Raw11Bit when FAKENECT_PATH is set (a fakenect recording)
  Registered,  // FREENECT_DEPTH_REGISTERED: millimetres, registered to color by libfreenect
  Raw11Bit,    // FREENECT_DEPTH_11BIT converted by kinect_raw_depth_to_mm; NOT registered
};

struct FreenectOptions {
  int device_index = 0;
  FreenectDepth depth = FreenectDepth::Auto;
  /// The color camera's focal length in pixels; 0: the Kinect v1's 525 at 640x480.
  double focal_px = 0.0;
};

/// Millimetres of a Kinect v1 raw 11-bit disparity value by the common approximation
/// 1000 / (3.3309495161 - 0.0030711016 raw) (OpenKinect's "depth to metres"), rounded;
/// 0 for the no-data value 2047 and for values outside the camera's range.
std::uint16_t kinect_raw_depth_to_mm(std::uint16_t raw);

class FreenectGrabber : public Grabber {
 public:
  /// Opens the device and starts both streams (640x480, RGB and depth). Throws `Error` when
  /// there is no device at `device_index`. A frame pairs the first color and depth images that
  /// arrive after the previous frame.
  explicit FreenectGrabber(const FreenectOptions& options = {});
  ~FreenectGrabber() override;
  FreenectGrabber(const FreenectGrabber&) = delete;
  FreenectGrabber& operator=(const FreenectGrabber&) = delete;

  std::optional<GrabbedFrame> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) override;
  bool is_live() const override { return true; }
  std::string description() const override;

  /// Whether depth is registered to color in the frames this grabber gives.
  bool depth_registered() const;
  /// What was assumed (the focal length, the depth mode), for the caller to log.
  std::vector<std::string> notes() const;

  /// Kinect devices libfreenect finds now.
  static int device_count();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handseg
