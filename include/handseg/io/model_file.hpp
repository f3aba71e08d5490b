#pragma once
// The versioned binary model file (docs/model-format.md): magic, version, payload size, the
// payload, and a 64-bit FNV-1a checksum, so a wrong, truncated or corrupted file is rejected
// with a precise message.

#include <cstdint>
#include <filesystem>
#include <string>

#include "handseg/io/model.hpp"

namespace handseg {

constexpr char kModelMagic[8] = {'H', 'A', 'N', 'D', 'S', 'E', 'G', '\x1a'};
// 2: a leaf's threshold field holds its skin share; 3: the probes' reference focal length.
constexpr std::uint32_t kModelVersion = 3;

/// The model's bytes; the same model gives the same bytes.
std::string serialize_model(const Model& model);
/// Parses bytes; `what` names the source in error messages.
Model deserialize_model(const std::string& bytes, const std::string& what = "model");

/// Writes to a temporary file and renames it into place.
void save_model(const Model& model, const std::filesystem::path& path);
Model load_model(const std::filesystem::path& path);

/// A readable summary (for `handseg inspect`).
std::string describe_model(const Model& model, std::size_t top_features = 20);

}  // namespace handseg
