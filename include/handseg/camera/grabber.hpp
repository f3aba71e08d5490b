#pragma once
// A source of RGB-D frames, one at a time: a live camera, a recording, a data-set folder or
// generated scenes. Every tool that takes frames takes a Grabber, so all of them run without a
// camera too.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"

namespace handseg {

struct GrabbedFrame {
  Frame frame;                          // color + depth registered to it + intrinsics
  std::int64_t index = 0;               // position in the source, from 0
  std::int64_t color_timestamp_us = 0;  // the source's clocks (0 where it has none)
  std::int64_t depth_timestamp_us = 0;
  cv::Mat mask;  // ground truth where the source has one (0/128/255), else empty
};

class Grabber {
 public:
  virtual ~Grabber() = default;

  /// The next frame, or nothing at the end of a finite source. Throws `Error` naming the
  /// source when no frame comes within `timeout` (a camera unplugged, a stalled recording).
  virtual std::optional<GrabbedFrame> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) = 0;

  /// Number of frames of a finite source; nothing for a live camera.
  virtual std::optional<std::int64_t> frame_count() const { return std::nullopt; }

  /// Makes the next `next()` return frame `index` (0-based). Throws for live sources and
  /// for an index outside [0, frame_count()).
  virtual void seek(std::int64_t index) {
    (void)index;
    detail::fail(description(), ": this source cannot seek");
  }

  /// True for a camera: frames come at its pace, and waiting for a key press makes sense.
  virtual bool is_live() const { return false; }

  /// What the source is, for messages ("recording Captured.oni", "session folder s01", ...).
  virtual std::string description() const = 0;

 protected:
  /// Shared range check for `seek`.
  void check_seek_index(std::int64_t index) const {
    const auto count = frame_count();
    if (index < 0 || (count && index >= *count))
      detail::fail(description(), ": cannot seek to frame ", index, "; it has ", count ? *count : 0,
                   " frames (0 to ", count ? *count - 1 : 0, ")");
  }
};

}  // namespace handseg
