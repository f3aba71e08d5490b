#pragma once
// Frames of a data-set session folder (docs/dataset.md), in order, with their masks when the
// folder has them. Seekable; no camera needed.

#include <filesystem>

#include "handseg/camera/grabber.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

class FolderGrabber : public Grabber {
 public:
  /// Throws naming the folder when it is not a session folder.
  explicit FolderGrabber(const std::filesystem::path& session_folder)
      : session_(open_session(session_folder)) {}
  /// A session's frames at the given intrinsics (its camera.yml, if any, is not read).
  FolderGrabber(const std::filesystem::path& session_folder, const Intrinsics& intrinsics)
      : session_(open_session(session_folder, intrinsics)) {}

  std::optional<GrabbedFrame> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) override;
  std::optional<std::int64_t> frame_count() const override {
    return static_cast<std::int64_t>(session_.frames.size());
  }
  void seek(std::int64_t index) override {
    check_seek_index(index);
    position_ = index;
  }
  std::string description() const override { return "session folder " + session_.folder.string(); }

  /// The session's reference frame (the scene without the hand).
  Frame reference() const { return session_.read_reference(); }
  const Session& session() const { return session_; }

 private:
  Session session_;
  std::int64_t position_ = 0;
};

}  // namespace handseg
