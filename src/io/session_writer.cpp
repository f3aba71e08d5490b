// SessionWriter: a session folder written incrementally (captures, generated scenes).

#include "handseg/io/session_writer.hpp"

#include <cstdio>

#include "handseg/core/atomic_file.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

namespace fs = std::filesystem;

SessionWriter::SessionWriter(fs::path folder, bool overwrite) : folder_(std::move(folder)) {
  if (!overwrite &&
      (fs::exists(folder_ / "camera.yml") || fs::exists(folder_ / "reference_depth.png")))
    detail::fail(folder_.string(),
                 ": already holds a session; choose another folder or remove it first");
  std::error_code ec;
  fs::create_directories(folder_ / "frames", ec);
  if (ec) detail::fail(folder_.string(), ": cannot create the session folder: ", ec.message());
}

void SessionWriter::write_reference(const Frame& reference,
                                    const std::vector<cv::Mat>& extra_depth_captures) {
  validate(reference, folder_.string() + ": the reference frame");
  write_camera_file(folder_, reference.intrinsics);
  write_image_atomically(folder_ / "reference_color.png", reference.color);
  write_image_atomically(folder_ / "reference_depth.png", reference.depth);
  for (std::size_t k = 0; k < extra_depth_captures.size(); ++k)
    write_image_atomically(folder_ / ("reference_depth_" + std::to_string(k + 1) + ".png"),
                           extra_depth_captures[k]);
}

std::string SessionWriter::write_frame(const Frame& frame,
                                       const std::vector<cv::Mat>& extra_depth_captures,
                                       const cv::Mat& mask) {
  char id[32];
  std::snprintf(id, sizeof id, "%06d", frames_);
  validate(frame, (folder_ / "frames" / id).string());
  const std::string base = (folder_ / "frames" / id).string();
  write_image_atomically(base + "_color.png", frame.color);
  write_image_atomically(base + "_depth.png", frame.depth);
  for (std::size_t k = 0; k < extra_depth_captures.size(); ++k)
    write_image_atomically(base + "_depth_" + std::to_string(k + 1) + ".png",
                           extra_depth_captures[k]);
  if (!mask.empty()) write_image_atomically(base + "_mask.png", mask);
  ++frames_;
  return id;
}

}  // namespace handseg
