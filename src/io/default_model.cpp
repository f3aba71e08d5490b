// Finding the installed default model.

#include "handseg/io/default_model.hpp"

#include <algorithm>
#include <cstdlib>

#include "handseg/core/error.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg {

std::vector<std::filesystem::path> default_model_candidates() {
  std::vector<std::filesystem::path> out;
  if (const char* chosen = std::getenv("HANDSEG_DEFAULT_MODEL"); chosen && *chosen)
    out.emplace_back(chosen);
  out.emplace_back(HANDSEG_INSTALLED_MODEL_DIR "/default.model");
  out.emplace_back(HANDSEG_SOURCE_MODEL_DIR "/default.model");
  return out;
}

std::filesystem::path default_model_path() {
  const auto candidates = default_model_candidates();
  std::string tried;
  for (const auto& c : candidates) {
    std::error_code error;
    if (std::filesystem::is_regular_file(c, error)) return c;
    tried += (tried.empty() ? "" : ", ") + c.string();
  }
  detail::fail("the default model is not installed (looked at ", tried,
               "); give a model file, or set HANDSEG_DEFAULT_MODEL");
}

Model load_default_model() {
  return load_model(default_model_path());
}

std::vector<std::string> installed_model_names() {
  return {"default", "realtime"};
}

bool is_installed_model_name(const std::string& argument) {
  const auto names = installed_model_names();
  std::error_code error;
  return std::find(names.begin(), names.end(), argument) != names.end() &&
         !std::filesystem::exists(argument, error);
}

std::filesystem::path installed_model_path(const std::string& name) {
  if (name == "default") return default_model_path();
  bool known = false;
  for (const auto& n : installed_model_names()) known |= n == name;
  if (!known) {
    std::string names;
    for (const auto& n : installed_model_names()) names += (names.empty() ? "" : ", ") + n;
    detail::fail("'", name, "' is not an installed model (", names, ")");
  }
  const std::filesystem::path candidates[] = {
      std::filesystem::path(HANDSEG_INSTALLED_MODEL_DIR) / (name + ".model"),
      std::filesystem::path(HANDSEG_SOURCE_MODEL_DIR) / (name + ".model")};
  for (const auto& c : candidates) {
    std::error_code error;
    if (std::filesystem::is_regular_file(c, error)) return c;
  }
  detail::fail("the installed model '", name, "' is not there (looked at ", candidates[0].string(),
               ", ", candidates[1].string(), ")");
}

}  // namespace handseg
