#pragma once
// The depth registration of a data set's frames (features/depth_registration.hpp): each frame's
// depth offset against its color, at the reference focal length, and their range. Training
// keeps it in a depth model; `handseg register` adds it to a model trained without it.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "handseg/features/depth_registration.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

struct MeasuredRegistration {
  std::optional<DepthRegistration> registration;  // none with fewer than 10 frames told
  std::size_t frames = 0;                         // frames read
  std::size_t told = 0;                           // frames whose offset could be told
};

/// Every frame of the sessions (as recorded), `threads` at a time (0: every core); the offsets
/// at `reference_focal_px`, each session at its own focal length.
MeasuredRegistration measure_depth_registration(const std::vector<Session>& sessions,
                                                double reference_focal_px, int threads = 0);

/// One line for a log: "depth registration of N frames: -2..3 px right, -2..2 px below the
/// color", or why there is none.
std::string describe_registration(const MeasuredRegistration& m);

}  // namespace handseg
