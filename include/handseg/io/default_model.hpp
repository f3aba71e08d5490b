#pragma once
// The default model, installed with the package (docs/default-model.md): a forest trained on
// real Kinect frames of people, for users who have trained nothing yet.

#include <filesystem>
#include <vector>

#include "handseg/io/model.hpp"

namespace handseg {

/// Where the default model is looked for, in order: the file named by the environment variable
/// HANDSEG_DEFAULT_MODEL when it is set, the installed share/handseg/models/default.model, and
/// the source tree's models/default.model (for builds that are not installed).
std::vector<std::filesystem::path> default_model_candidates();

/// The first candidate that exists; throws naming every place looked at when none does.
std::filesystem::path default_model_path();

/// load_model(default_model_path()).
Model load_default_model();

}  // namespace handseg
