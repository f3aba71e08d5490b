#pragma once
// A trained model: what the forest's columns are, the forest, the chosen thresholds, the
// importance and how it was trained; a segmentation model (Model) reads features of RGB-D frames,
// a tabular model (TabularModel) the columns of a table. Saved and loaded by io/model_file.hpp.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handseg/features/depth_registration.hpp"
#include "handseg/features/extractor_catalog.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/forest/forest.hpp"
#include "handseg/forest/forest_parameters.hpp"
#include "handseg/forest/importance.hpp"

namespace handseg {

/// The feature space a segmentation model's columns come from: the 229 features of (3.21) with
/// their parameters, then the features of extractors written outside the library.
struct FeatureSpace {
  // The parameters of the 229 layout (3.21).
  GaborBank::Parameters gabor;
  DepthDifference::Parameters depth;
  std::vector<ProbePair> probe_pairs;
  // The focal length (pixels) at which probe_pairs' offsets apply; a frame of another camera
  // or resolution scales them by its own focal length over this (depth_probes_for_camera).
  double reference_focal_px = kReferenceFocalPx;
  // Extractors written outside the library, whose features follow the 229.
  std::vector<SavedExtractor> extractors;
  // Each frame's colors balanced before its planes (features/color_constancy.hpp).
  std::optional<ShadesOfGray> color_constancy;
  // Each frame's colors smoothed by a Gaussian of this sigma (pixels) after their balance; 0:
  // none (features/color_smoothing.hpp).
  double color_smoothing_px = 0.0;
  // The depth's offsets against the color in the training frames, at reference_focal_px; a
  // frame whose depth lies further off is moved back into them before it is segmented
  // (features/depth_registration.hpp). None: each frame's depth as it comes.
  std::optional<DepthRegistration> depth_registration;

  static FeatureSpace hand(const HandFeatures& set) {
    FeatureSpace space;
    space.gabor = set.get<GaborBank>().parameters();
    space.depth = set.get<DepthDifference>().parameters();
    space.probe_pairs = set.get<DepthDifference>().pairs();
    for (const auto& e : set.get<CustomExtractors>().extractors())
      space.extractors.push_back(SavedExtractor::of(e));
    space.color_constancy = set.color_constancy();
    space.color_smoothing_px = set.color_smoothing();
    return space;
  }

  /// The 229 layout, and the extractors written outside the library (an error naming one that
  /// the program loading the model did not provide).
  HandFeatures hand_features() const {
    std::vector<std::shared_ptr<const Extractor>> made;
    for (const SavedExtractor& e : extractors) {
      if (!e.extractor)
        detail::fail("the model's features include the extractor '", e.name, "' (version ",
                     e.version,
                     "), which this program does not provide: load the model with an "
                     "ExtractorCatalog that has it");
      made.push_back(e.extractor);
    }
    return make_hand_features(gabor, DepthDifference(depth, probe_pairs), std::move(made),
                              color_constancy, color_smoothing_px);
  }

  /// The number of built-in features: the 229 of (3.21) with the default probe count.
  std::size_t built_in_size() const {
    return 3 * ColorPatch<RgbSpace>::kSize + GaborBank::kSize + probe_pairs.size();
  }

  std::size_t size() const {
    std::size_t n = built_in_size();
    for (const SavedExtractor& e : extractors) n += e.features;
    return n;
  }
  /// A feature's name; "extractor.k" for a feature of an extractor that the program lacks.
  std::string name(std::size_t index) const {
    if (index < built_in_size())
      return make_hand_features(gabor, DepthDifference(depth, probe_pairs)).name(index);
    const auto [e, k] = saved_extractor_of(index);
    return e->extractor ? e->extractor->feature_name(k) : e->name + "." + std::to_string(k);
  }
  /// Whether a feature reads depth (the depth pairs, and an extractor's that says so).
  bool uses_depth(std::size_t index) const {
    if (index < built_in_size()) return index >= 3 * ColorPatch<RgbSpace>::kSize + GaborBank::kSize;
    return saved_extractor_of(index).first->uses_depth;
  }

 private:
  // The saved extractor of a feature after the built-in ones, and the feature's index in it.
  std::pair<const SavedExtractor*, std::size_t> saved_extractor_of(std::size_t index) const {
    std::size_t first = built_in_size();
    for (const SavedExtractor& e : extractors) {
      if (index < first + e.features) return {&e, index - first};
      first += e.features;
    }
    detail::fail("feature index ", index, " is out of range (", size(), " features)");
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

/// The forest that votes where a depth model cannot: on pixels without valid depth (nearer than
/// the camera's minimum range, sunlight, dark or shiny skin, edges). It reads color and texture
/// features of the model's space only and has as many trees as the model's forest; its votes
/// are put on that forest's scale (no_depth_votes_on_main_scale), so one threshold segments
/// every pixel (docs/model-format.md).
struct NoDepthForest {
  std::vector<std::uint16_t> selected;  // forest column j is feature selected[j]; none reads depth
  Forest forest;
  int skin_threshold = 0;  // votes > threshold is hand, on its own votes; always chosen
};

struct Model {
  FeatureSpace features;
  std::vector<std::uint16_t> selected;  // forest column j is feature selected[j] of the space
  Forest forest;
  std::optional<int> skin_threshold;           // a pixel is skin when votes > threshold
  std::optional<int> filtered_skin_threshold;  // the same after the post-filter (§4.4)
  Importance importance;                       // per forest column; may be empty
  TrainingInfo training;
  // A depth model's votes on pixels without valid depth; without it they get 0 votes (§3.3.1).
  std::optional<NoDepthForest> no_depth;

  /// Whether the forest reads depth features (then invalid-depth pixels get 0 votes, §3.3.1,
  /// or the no-depth forest's).
  bool uses_depth() const {
    for (auto i : selected)
      if (features.uses_depth(i)) return true;
    return false;
  }
};

/// A forest trained on a table (`handseg forest train`, Python's `handseg.train_forest`): every
/// column of the table a feature, named, the forest reading them in that order.
struct TabularModel {
  std::vector<std::string> column_names;  // one per column of the training table
  Forest forest;                          // on exactly those columns
  Importance importance;                  // per column; may be empty
  TrainingInfo training;
};

/// Throws `Error`, its message starting with `what`, unless the model keeps every rule a
/// segmenter and a model file need: a non-empty selection of features of its space and a forest
/// with trees on exactly those columns; chosen thresholds within the trees' votes; importance
/// lists empty or one value per column, finite; a no-depth forest only beside a hand forest that
/// reads depth, with as many trees, on color and texture features, both thresholds chosen.
/// `Segmenter`, `save_model` and `load_model` all check a model through it.
void check_model(const Model& model, const std::string& what);
/// The same for a tabular model: a forest with trees on exactly its columns, one name per column,
/// importance lists empty or one finite value per column.
void check_model(const TabularModel& model, const std::string& what);

/// The threshold a segmentation applies: `given` when there is one, else the model's chosen one,
/// the post-filter's when the votes are post-filtered; none when the model has none chosen.
/// Every front end (Segmenter, HandTracker, the tool, Python, ROS) resolves it here.
inline std::optional<int> resolve_threshold(const Model& model, std::optional<int> given,
                                            bool post_filter) {
  if (given) return given;
  return post_filter ? model.filtered_skin_threshold : model.skin_threshold;
}

/// The no-depth forest's votes `v` on the main forest's scale of `trees` votes: monotone, 0 and
/// `trees` kept, and v > its threshold exactly when the result is > the main threshold, so the
/// model's mask is the same whichever forest voted. Both thresholds must be chosen (>= 0).
inline std::uint8_t no_depth_votes_on_main_scale(int v, int no_depth_threshold, int main_threshold,
                                                 int trees) {
  if (v >= trees) return static_cast<std::uint8_t>(trees);
  if (v <= no_depth_threshold)
    return static_cast<std::uint8_t>(
        no_depth_threshold == 0 ? 0 : v * main_threshold / no_depth_threshold);
  const int above = trees - no_depth_threshold - 1;  // votes above the threshold but the first
  const int scaled =
      above == 0 ? 0 : (v - no_depth_threshold - 1) * (trees - main_threshold - 1) / above;
  return static_cast<std::uint8_t>(main_threshold + 1 + scaled);
}

}  // namespace handseg
