#pragma once
// The frame source of `handseg live` and `handseg capture`: --device[=URI] | --oni FILE |
// --folder SESSION | --synthetic, into a Grabber.

#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "handseg/camera/grabber.hpp"

namespace handseg::cli {

/// Opens the source the arguments name (exactly one of them); logs what the source assumed.
/// `allow_folder` is false for capture, which makes a session folder rather than reading one.
std::unique_ptr<Grabber> open_frame_source(const Arguments& a, const LogCallback& log,
                                           bool allow_folder);

}  // namespace handseg::cli
