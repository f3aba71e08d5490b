// FolderGrabber: a session folder read frame by frame.

#include "handseg/camera/folder_grabber.hpp"

namespace handseg {

std::optional<GrabbedFrame> FolderGrabber::next(std::chrono::milliseconds) {
  if (position_ >= static_cast<std::int64_t>(session_.frames.size())) return std::nullopt;
  const std::string& id = session_.frames[static_cast<std::size_t>(position_)];
  GrabbedFrame g;
  g.frame = session_.read_frame(id);
  g.index = position_++;
  if (session_.has_mask(id)) {
    g.mask = session_.read_mask(id);
    if (g.mask.size() != g.frame.color.size())
      detail::fail(session_.mask(id).string(), ": the mask's size differs from the frame's");
  }
  return g;
}

}  // namespace handseg
