// SyntheticGrabber: a generated session served frame by frame, the reference first.

#include "handseg/camera/synthetic_grabber.hpp"

#include "handseg/io/dataset.hpp"

namespace handseg {

SyntheticGrabber::SyntheticGrabber(const SceneParameters& parameters, int hand_frames,
                                   std::uint64_t seed) {
  if (hand_frames < 0)
    detail::fail("generated scenes: the number of frames must not be negative; got ", hand_frames);
  session_ = generate_session(parameters, hand_frames, seed);
}

std::optional<GrabbedFrame> SyntheticGrabber::next(std::chrono::milliseconds) {
  if (position_ >= *frame_count()) return std::nullopt;
  GrabbedFrame g;
  g.index = position_;
  // A generated clock at 30 frames per second.
  g.color_timestamp_us = g.depth_timestamp_us = position_ * 1000000 / 30;
  if (position_ == 0) {
    g.frame = session_.reference;
    g.mask = cv::Mat(g.frame.depth.size(), CV_8U, cv::Scalar(mask_value::non_skin));
    g.mask.setTo(mask_value::invalid, g.frame.depth <= kInvalidDepthMm);
  } else {
    const SyntheticFrame& f = session_.frames[static_cast<std::size_t>(position_ - 1)];
    g.frame = f.frame;
    g.mask = f.exact_mask;
  }
  ++position_;
  return g;
}

}  // namespace handseg
