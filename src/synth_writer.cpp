// Writing generated sessions in the data-set folder format.

#include <cstdio>

#include "handseg/core/atomic_file.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {

void write_session(const SyntheticSession& session, const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  fs::create_directories(folder / "frames");
  write_camera_file(folder, session.reference.intrinsics);
  write_image_atomically(folder / "reference_color.png", session.reference.color);
  write_image_atomically(folder / "reference_depth.png", session.reference.depth);
  for (std::size_t k = 0; k < session.extra_reference_captures.size(); ++k)
    write_image_atomically(folder / ("reference_depth_" + std::to_string(k + 1) + ".png"), session.extra_reference_captures[k]);
  for (std::size_t i = 0; i < session.frames.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof id, "%06zu", i);
    const SyntheticFrame& f = session.frames[i];
    const fs::path base = folder / "frames" / id;
    write_image_atomically(base.string() + "_color.png", f.frame.color);
    write_image_atomically(base.string() + "_depth.png", f.frame.depth);
    for (std::size_t k = 0; k < f.extra_depth_captures.size(); ++k)
      write_image_atomically(base.string() + "_depth_" + std::to_string(k + 1) + ".png", f.extra_depth_captures[k]);
    write_image_atomically(base.string() + "_mask.png", f.exact_mask);
  }
}

}  // namespace handseg
