#pragma once
// A trained model: what the forest's columns are, the forest, the chosen thresholds, the
// importance and how it was trained. Saved and loaded by io/model_file.hpp.

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/features/feature_set.hpp"
#include "handseg/forest/forest.hpp"
#include "handseg/forest/forest_parameters.hpp"
#include "handseg/forest/importance.hpp"

namespace handseg {

/// The feature space a model's columns come from.
struct FeatureSpace {
  enum class Kind : std::uint8_t { Hand = 0, Tabular = 1 };
  Kind kind = Kind::Hand;
  // Kind::Hand: the parameters of the 229 layout (3.21).
  GaborBank::Parameters gabor;
  DepthDifference::Parameters depth;
  std::vector<ProbePair> probe_pairs;
  // The focal length (pixels) at which probe_pairs' offsets apply; a frame of another camera
  // or resolution scales them by its own focal length over this (depth_probes_for_camera).
  double reference_focal_px = kReferenceFocalPx;
  // Kind::Tabular: one name per column of the training data.
  std::vector<std::string> column_names;

  static FeatureSpace hand(const HandFeatures& set) {
    FeatureSpace space;
    space.kind = Kind::Hand;
    space.gabor = set.get<GaborBank>().parameters();
    space.depth = set.get<DepthDifference>().parameters();
    space.probe_pairs = set.get<DepthDifference>().pairs();
    return space;
  }
  static FeatureSpace tabular(std::vector<std::string> names) {
    FeatureSpace space;
    space.kind = Kind::Tabular;
    space.column_names = std::move(names);
    return space;
  }

  /// The 229 layout of a Kind::Hand space.
  HandFeatures hand_features() const {
    if (kind != Kind::Hand) detail::fail("the model was trained on tabular data, not on RGB-D frames");
    return make_hand_features(gabor, DepthDifference(depth, probe_pairs));
  }

  std::size_t size() const { return kind == Kind::Hand ? hand_features().size() : column_names.size(); }
  std::string name(std::size_t index) const {
    return kind == Kind::Hand ? hand_features().name(index) : column_names.at(index);
  }
};

/// How the model was trained.
struct TrainingInfo {
  ForestParameters parameters;
  std::uint64_t points = 0;
  std::uint64_t skin_points = 0;
  std::uint64_t images = 0;
  double oob_accuracy = 0.0;
  std::string description;  // free text: data set, feature choice, command line
};

struct Model {
  FeatureSpace features;
  std::vector<std::uint16_t> selected;  // forest column j is feature selected[j] of the space
  Forest forest;
  int skin_threshold = -1;              // a pixel is skin when votes > threshold; -1: not chosen
  int filtered_skin_threshold = -1;     // the same after the post-filter (§4.4)
  Importance importance;                // per forest column; may be empty
  TrainingInfo training;

  /// Whether the forest reads depth features (then invalid-depth pixels get 0 votes, §3.3.1).
  bool uses_depth() const {
    if (features.kind != FeatureSpace::Kind::Hand) return false;
    const HandFeatures set = features.hand_features();
    for (auto i : selected)
      if (set.uses_depth(i)) return true;
    return false;
  }
};

}  // namespace handseg
