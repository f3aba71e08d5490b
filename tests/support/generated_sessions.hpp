#pragma once
// Generated sessions written as a data set for tests: folder/s0, folder/s1, ...

#include <cstdint>
#include <filesystem>
#include <string>

#include "handseg/synth/scene.hpp"

namespace handseg::testing {

/// Writes `sessions` generated sessions of `frames` frames of cols x rows pixels each, the
/// session s from seed first_seed + s, as folder/s<s>.
inline void write_generated_sessions(const std::filesystem::path& folder, int sessions, int frames,
                                     std::uint64_t first_seed, int cols, int rows) {
  SceneParameters p;
  p.cols = cols;
  p.rows = rows;
  for (int s = 0; s < sessions; ++s)
    write_session(generate_session(p, frames, first_seed + static_cast<std::uint64_t>(s)),
                  folder / ("s" + std::to_string(s)));
}

/// The first frame of a generated session (a hand over a desk) of cols x rows pixels.
inline Frame generated_frame(int cols, int rows, std::uint64_t seed) {
  SceneParameters p;
  p.cols = cols;
  p.rows = rows;
  return generate_session(p, 1, seed).frames.at(0).frame;
}

}  // namespace handseg::testing
