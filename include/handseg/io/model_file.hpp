#pragma once
// The versioned binary model file (docs/model-format.md): magic, version, payload size, the
// payload, and a 64-bit FNV-1a checksum, so a wrong, truncated or corrupted file is rejected
// with a precise message.

#include <cstdint>
#include <filesystem>
#include <string>

#include "handseg/features/extractor_catalog.hpp"
#include "handseg/io/model.hpp"

namespace handseg {

constexpr char kModelMagic[8] = {'H', 'A', 'N', 'D', 'S', 'E', 'G', '\x1a'};
// 2: a leaf's threshold field holds its skin share; 3: the probes' reference focal length;
// 4: extractors written outside the library; 5: the no-depth forest; 6: the depth features'
// floor for missing probes; 7: color constancy; 8: color smoothing; 9: the training frames' depth
// registration. Each model is written in the oldest version that holds it, so that older builds
// read what they can.
constexpr std::uint32_t kModelVersion = 9;

/// Limits a model file's fields must keep (docs/model-format.md), so that a loaded model is
/// always safe to run: larger Gabor kernels take minutes and gigabytes per frame. Trees are at
/// most kMaxTreeDepth deep.
constexpr int kMaxGaborHalfSize = 64;
constexpr double kMaxGaborSigmaStart = 64.0;
constexpr double kMaxGaborGamma = 16.0;
constexpr double kMaxProbeOffset = 1e5;

/// The format version `model` is written in: 9 with a depth registration, 8 with color
/// smoothing, 7 with color constancy, 6 with a floor for missing depth probes, 5 with a no-depth
/// forest, 4 with extractors of its own, else 3.
inline std::uint32_t model_file_version(const Model& model) {
  if (model.features.depth_registration) return 9;
  if (!(model.features.color_smoothing_px == 0.0)) return 8;  // a bad sigma too: refused on read
  if (model.features.color_constancy) return 7;
  if (model.features.depth.missing_depth_floor_mm) return 6;
  if (model.no_depth) return 5;
  return model.features.extractors.empty() ? 3 : 4;
}
/// Tabular models are written in version 3 (every later version reads them).
constexpr std::uint32_t kTabularModelVersion = 3;

/// What a model file holds: a model that segments RGB-D frames (Model) or a forest trained on a
/// table (TabularModel).
enum class ModelKind : std::uint8_t { Segmentation = 0, Tabular = 1 };
/// The kind of model in a file's bytes, after checking the file's header and checksum (an error
/// naming `what` otherwise); the rest is checked when the model is read.
ModelKind model_kind(const std::string& bytes, const std::string& what = "model");
/// The kind of model in a file, from its header and first field alone (the magic number
/// checked); loading it checks the rest.
ModelKind model_file_kind(const std::filesystem::path& path);

/// The model's bytes; the same model gives the same bytes. Written as they are, unchecked: the
/// reader refuses a model that breaks check_model's rules, so bytes can be made to test it.
std::string serialize_model(const Model& model);
/// Parses bytes and checks the model (check_model); `what` names the source in error messages.
/// A model whose features include extractors written outside the library needs them in
/// `extractors` (an error naming the missing one otherwise, unless the catalog keeps unknown
/// ones).
Model deserialize_model(const std::string& bytes, const std::string& what = "model",
                        const ExtractorCatalog& extractors = {});

/// Checks the model (check_model), then writes it to a temporary file and renames it into place.
void save_model(const Model& model, const std::filesystem::path& path);
Model load_model(const std::filesystem::path& path, const ExtractorCatalog& extractors = {});

/// The same for tabular models. A segmentation model's file read as a tabular one, or the other
/// way round, is an error that says which call reads it.
std::string serialize_model(const TabularModel& model);
TabularModel deserialize_tabular_model(const std::string& bytes, const std::string& what = "model");
void save_model(const TabularModel& model, const std::filesystem::path& path);
TabularModel load_tabular_model(const std::filesystem::path& path);

/// A readable summary (for `handseg inspect`).
std::string describe_model(const Model& model, std::size_t top_features = 20);
std::string describe_model(const TabularModel& model, std::size_t top_features = 20);

}  // namespace handseg
