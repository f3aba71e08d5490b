#pragma once
// Options shared by the commands that train segmentation models.

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include "cli.hpp"
#include "handseg/pipeline/train_model.hpp"

namespace handseg::cli {

/// --ground-truth mask|label (default mask).
inline GroundTruth ground_truth_option(const Arguments& a) {
  const std::string name = a.get("ground-truth", "mask");
  try {
    return ground_truth_named(name);
  } catch (const Error& e) {
    throw UsageError(std::string("--ground-truth: ") + e.what());
  }
}

/// The option names read by model_training_options.
inline ModelTrainingOptions model_training_options(const Arguments& a) {
  ModelTrainingOptions o;
  const std::string features = a.get("features", "both");
  o.subset = static_cast<std::size_t>(a.integer("subset", 0));
  if (features.rfind("subset:", 0) == 0) {  // "--features subset:60" = all 229, then the top 60
    const std::string count = features.substr(7);
    if (count.empty() || count.size() > 5 || count.find_first_not_of("0123456789") != count.npos ||
        std::stoul(count) == 0)
      throw UsageError("--features " + features + ": give subset:N with N a number of features");
    o.subset = static_cast<std::size_t>(std::stoul(count));
  } else {
    try {
      o.features = FeatureChoice::parse(features);
    } catch (const Error& e) {
      throw UsageError(std::string("--features: ") + e.what());
    }
  }
  o.roi = a.has("roi");
  o.post_filter = a.has("post-filter");
  o.forest.trees = static_cast<int>(a.integer("trees", o.forest.trees));
  o.forest.max_depth = static_cast<int>(a.integer("depth", o.forest.max_depth));
  o.forest.min_samples_split = static_cast<std::size_t>(
      a.integer("min-split", static_cast<long long>(o.forest.min_samples_split)));
  o.forest.features_per_node = static_cast<int>(a.integer("mtry", 0));
  o.forest.sample_fraction = a.number("fraction", o.forest.sample_fraction);
  o.forest.with_replacement = a.has("replacement");
  o.forest.seed = static_cast<std::uint64_t>(a.integer("seed", 1));
  o.forest.threads = static_cast<int>(a.integer("threads", 0));
  o.seed = o.forest.seed;
  const auto per_class = static_cast<std::size_t>(a.integer("points", 1000));
  o.points.skin = o.points.non_skin = per_class;
  o.ground_truth = ground_truth_option(a);
  o.threshold_images = static_cast<std::size_t>(a.integer("threshold-images", 0));
  if (a.has("threshold")) o.skin_threshold = static_cast<int>(a.integer("threshold", 0));
  o.reference_focal_px = a.number("reference-focal", o.reference_focal_px);
  o.depth.seed =
      static_cast<std::uint64_t>(a.integer("depth-seed", static_cast<long long>(o.depth.seed)));
  if (a.has("depth-distribution"))
    o.depth.distribution = offset_distribution_from_string(a.get("depth-distribution"));
  const long long floor_mm = a.integer("missing-depth", 0);
  if (floor_mm < 0 || floor_mm > 65535)
    throw UsageError("--missing-depth " + std::to_string(floor_mm) +
                     ": give 0 (the frame's maximum depth) to 65535 mm");
  o.depth.missing_depth_floor_mm = static_cast<std::uint16_t>(floor_mm);
  o.no_depth_forest = a.has("no-depth-forest");
  o.depth_registration = !a.has("no-depth-registration");
  if (a.has("no-depth-subset")) {
    const long long n = a.integer("no-depth-subset", 0);
    if (n < 1 || n > 65536)
      throw UsageError("--no-depth-subset " + a.get("no-depth-subset") +
                       ": give the number of color and texture features to keep, 1 or more");
    if (!o.no_depth_forest)
      throw UsageError("--no-depth-subset " + a.get("no-depth-subset") +
                       ": it sizes the no-depth forest; give --no-depth-forest too");
    o.no_depth_subset = static_cast<std::size_t>(n);
  }
  if (a.has("color-constancy")) {
    const std::string c = a.get("color-constancy");
    if (c == "shades-of-gray") {
      o.color_constancy = ShadesOfGray{};
    } else if (c.rfind("shades-of-gray=", 0) == 0) {
      char* end = nullptr;
      const double p = std::strtod(c.c_str() + 15, &end);
      o.color_constancy = ShadesOfGray{p};
      if (end == c.c_str() + 15 || *end != '\0' || !is_valid_shades_of_gray(*o.color_constancy))
        throw UsageError("--color-constancy " + c + ": the norm P is a number from 1 to 16");
    } else if (c != "none") {
      throw UsageError("--color-constancy " + c +
                       ": use none, shades-of-gray (p = 6) or shades-of-gray=P (1 = gray world)");
    }
  }
  o.color_smoothing_px = a.number("smooth-colors", 0.0);
  if (!is_valid_color_smoothing(o.color_smoothing_px))
    throw UsageError("--smooth-colors " + a.get("smooth-colors") +
                     ": give a sigma of 0 (none) to 16 px");
  const long long copies = a.integer("augment", 0);
  if (copies < 0 || copies > 64)
    throw UsageError("--augment " + std::to_string(copies) + ": give 0 to 64 copies per image");
  o.augment.copies = static_cast<std::size_t>(copies);
  o.augment.seed = static_cast<std::uint64_t>(a.integer("augment-seed", 1));
  if (a.has("augment-changes")) {
    const std::string list = a.get("augment-changes");
    o.augment.photometric = o.augment.white_balance = o.augment.mirror = o.augment.geometric =
        false;
    o.augment.set_sensor(false);
    using Turn = void (*)(AugmentationOptions&);
    static const std::pair<const char*, Turn> kChanges[] = {
        {"photometric", [](AugmentationOptions& g) { g.photometric = true; }},
        {"white-balance", [](AugmentationOptions& g) { g.white_balance = true; }},
        {"sensor", [](AugmentationOptions& g) { g.set_sensor(true); }},
        {"depth-gaps", [](AugmentationOptions& g) { g.set_depth_gaps(true); }},
        {"misregistration", [](AugmentationOptions& g) { g.misregistration = true; }},
        {"depth-noise", [](AugmentationOptions& g) { g.depth_noise = true; }},
        {"edge-holes", [](AugmentationOptions& g) { g.edge_holes = true; }},
        {"min-range", [](AugmentationOptions& g) { g.min_range = true; }},
        {"range-filter", [](AugmentationOptions& g) { g.range_filter = true; }},
        {"low-light", [](AugmentationOptions& g) { g.low_light = true; }},
        {"mirror", [](AugmentationOptions& g) { g.mirror = true; }},
        {"geometric", [](AugmentationOptions& g) { g.geometric = true; }}};
    std::stringstream in(list);
    std::string kind;
    while (std::getline(in, kind, ',')) {
      const auto* found = std::find_if(std::begin(kChanges), std::end(kChanges),
                                       [&](const auto& c) { return kind == c.first; });
      if (found == std::end(kChanges)) {
        std::string names;
        for (const auto& c : kChanges) names += (names.empty() ? "" : ", ") + std::string(c.first);
        throw UsageError("--augment-changes: '" + kind + "' is unknown (use " + names + ")");
      }
      found->second(o.augment);
    }
  }
  return o;
}

/// The model's training summary, for the terminal.
std::string training_summary(const Model& model, const ModelTrainingReport& report);

}  // namespace handseg::cli
