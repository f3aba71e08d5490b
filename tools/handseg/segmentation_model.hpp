#pragma once
// The segmentation model named on a command line and the threshold to apply to its votes.

#include <string>

#include "cli.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

struct SegmentationModel {
  Model model;
  int threshold = -1;  // votes above it are hand
  bool post_filter = false;
};

/// Loads a hand model; the threshold is --threshold, else the model's chosen one (the
/// post-filter's with --post-filter). `tabular_hint` says what to use for a tabular model.
inline SegmentationModel load_segmentation_model(const Arguments& a, const std::string& path, const std::string& tabular_hint) {
  SegmentationModel s;
  s.model = load_model(path);
  if (s.model.features.kind != FeatureSpace::Kind::Hand)
    throw Error(path + ": this model was trained on tabular data; " + tabular_hint);
  s.post_filter = a.has("post-filter");
  s.threshold = static_cast<int>(a.integer("threshold", -1));
  if (s.threshold < 0) s.threshold = s.post_filter ? s.model.filtered_skin_threshold : s.model.skin_threshold;
  if (s.threshold < 0)
    throw Error(path + ": the model has no chosen threshold" + (s.post_filter ? " for the post-filter" : "") +
                "; give --threshold");
  return s;
}

}  // namespace handseg::cli
