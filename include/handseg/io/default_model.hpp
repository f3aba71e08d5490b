#pragma once
// The default model, installed with the package (docs/default-model.md): a forest trained on
// real Kinect frames of people, for users who have trained nothing yet.

#include <filesystem>
#include <string>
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

/// The installed models by name (docs/default-model.md): "default", and "realtime", a forest of
/// 30 trees on the 150 most important features with a no-depth forest on 60, a third to a half of
/// the default's time per frame.
std::vector<std::string> installed_model_names();

/// Whether `argument` names an installed model rather than a file: one of the names, and no file
/// or folder of that name exists (a path always wins).
bool is_installed_model_name(const std::string& argument);

/// Where the installed model `name` is: for "default", default_model_path(); otherwise the
/// installed share/handseg/models/NAME.model, then the source tree's models/NAME.model.
/// Throws naming the places looked at, or the names there are.
std::filesystem::path installed_model_path(const std::string& name);

}  // namespace handseg
