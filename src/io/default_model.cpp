// Finding the installed default model.

#include "handseg/io/default_model.hpp"

#include <cstdlib>

#include "handseg/core/error.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg {

std::vector<std::filesystem::path> default_model_candidates() {
  std::vector<std::filesystem::path> out;
  if (const char* chosen = std::getenv("HANDSEG_DEFAULT_MODEL"); chosen && *chosen) out.emplace_back(chosen);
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
  detail::fail("the default model is not installed (looked at ", tried, "); give a model file, or set HANDSEG_DEFAULT_MODEL");
}

Model load_default_model() { return load_model(default_model_path()); }

}  // namespace handseg
