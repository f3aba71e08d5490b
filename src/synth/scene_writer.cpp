// Writing generated sessions in the data-set folder format.

#include "handseg/io/session_writer.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {

void write_session(const SyntheticSession& session, const std::filesystem::path& folder) {
  SessionWriter writer(folder, /*overwrite=*/true);
  writer.write_reference(session.reference, session.extra_reference_captures);
  for (const SyntheticFrame& f : session.frames)
    writer.write_frame(f.frame, f.extra_depth_captures, f.exact_mask);
}

}  // namespace handseg
