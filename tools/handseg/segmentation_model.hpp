#pragma once
// The segmentation model named on a command line and the threshold to apply to its votes.

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg::cli {

struct SegmentationModel {
  Model model;
  int threshold = -1;  // votes above it are hand
  bool post_filter = false;
  double no_depth_anchor_cm2 = kNoDepthAnchorCm2;  // --no-depth-anchor
  double min_hand_cm2 = kMinHandCm2;               // --min-hand
};

/// An option of a surface in cm2 (0 or more, finite; `zero` says what 0 does).
inline double surface_option(const Arguments& a, const std::string& name, double fallback,
                             const std::string& zero) {
  const double cm2 = a.number(name, fallback);
  if (!is_valid_no_depth_anchor(cm2))
    throw UsageError("--" + name + " " + a.get(name) + ": give 0 (" + zero + ") or more cm2");
  return cm2;
}

/// --no-depth-anchor CM2: how much hand with depth a no-depth forest's votes must join.
inline double no_depth_anchor_option(const Arguments& a) {
  return surface_option(a, "no-depth-anchor", kNoDepthAnchorCm2, "every no-depth vote");
}

/// --min-hand CM2: the surface with depth a region of hand needs (SegmentRequest::min_hand_cm2).
inline double min_hand_option(const Arguments& a) {
  return surface_option(a, "min-hand", kMinHandCm2, "every region");
}

/// Whether `path` names a model file: it ends in ".model" or starts with the format's magic
/// number. Commands whose model is optional tell it from their inputs (images, folders) so.
inline bool is_model_file(const std::string& path) {
  const std::string suffix = ".model";
  if (path.size() > suffix.size() &&
      path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0)
    return true;
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof(kModelMagic)] = {};
  return in.read(magic, sizeof magic) && std::memcmp(magic, kModelMagic, sizeof magic) == 0;
}

/// The model path among the positional arguments: the first when it is a model file or the name
/// of an installed model ("realtime"; not a file or folder of that name) (removed from
/// `positional`), else the installed default model (docs/default-model.md).
inline std::string take_model_path(std::vector<std::string>& positional) {
  if (!positional.empty()) {
    const std::string first = positional.front();
    const bool installed_name = is_installed_model_name(first);
    if (installed_name || is_model_file(first)) {
      positional.erase(positional.begin());
      return installed_name ? installed_model_path(first).string() : first;
    }
  }
  return default_model_path().string();
}

/// Loads a hand model; the threshold is --threshold, else the model's chosen one (the
/// post-filter's with --post-filter). A tabular model's file is an error that says so.
inline SegmentationModel load_segmentation_model(const Arguments& a, const std::string& path) {
  SegmentationModel s;
  s.model = load_model(path);
  s.post_filter = a.has("post-filter");
  s.no_depth_anchor_cm2 = no_depth_anchor_option(a);
  s.min_hand_cm2 = min_hand_option(a);
  std::optional<int> given;
  if (a.has("threshold")) {
    given = static_cast<int>(a.integer("threshold", 0));
    const int trees = static_cast<int>(s.model.forest.tree_count());
    if (*given < 0 || *given >= trees)
      throw UsageError("--threshold " + a.get("threshold") + ": the model has " +
                       std::to_string(trees) + " trees; give 0 to " + std::to_string(trees - 1) +
                       " (votes > T is hand)");
  }
  const std::optional<int> threshold = resolve_threshold(s.model, given, s.post_filter);
  if (!threshold)
    throw Error(path + ": the model has no chosen threshold" +
                (s.post_filter ? " for the post-filter" : "") + "; give --threshold");
  s.threshold = *threshold;
  return s;
}

}  // namespace handseg::cli
