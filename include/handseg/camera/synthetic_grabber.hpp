#pragma once
// Generated desk scenes as a camera: frame 0 is the scene without the hand (what a person
// captures first as the reference, §3.1), the others add the hand, each with its exact mask.

#include "handseg/camera/grabber.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {

class SyntheticGrabber : public Grabber {
 public:
  /// `hand_frames` frames with the hand after the reference; deterministic from `seed`.
  SyntheticGrabber(const SceneParameters& parameters, int hand_frames, std::uint64_t seed);

  std::optional<GrabbedFrame> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) override;
  std::optional<std::int64_t> frame_count() const override {
    return static_cast<std::int64_t>(session_.frames.size()) + 1;
  }
  void seek(std::int64_t index) override {
    check_seek_index(index);
    position_ = index;
  }
  std::string description() const override { return "generated scenes"; }

 private:
  SyntheticSession session_;
  std::int64_t position_ = 0;
};

}  // namespace handseg
