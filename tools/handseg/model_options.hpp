#pragma once
// Options shared by the commands that train segmentation models.

#include <cstdlib>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "handseg/pipeline/train_model.hpp"

namespace handseg::cli {

/// The option names read by model_training_options.
inline ModelTrainingOptions model_training_options(const Arguments& a) {
  ModelTrainingOptions o;
  o.features = a.get("features", "both");
  o.subset = static_cast<std::size_t>(a.integer("subset", 0));
  if (o.features.rfind("subset:", 0) == 0) {  // "--features subset:60" = all 229, then the top 60
    o.subset = static_cast<std::size_t>(std::stoul(o.features.substr(7)));
    o.features = "both";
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
  o.ground_truth = a.get("ground-truth", "mask");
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
    std::stringstream in(list);
    std::string kind;
    while (std::getline(in, kind, ',')) {
      if (kind == "photometric")
        o.augment.photometric = true;
      else if (kind == "white-balance")
        o.augment.white_balance = true;
      else if (kind == "sensor")
        o.augment.set_sensor(true);
      else if (kind == "depth-gaps")
        o.augment.set_depth_gaps(true);
      else if (kind == "misregistration")
        o.augment.misregistration = true;
      else if (kind == "depth-noise")
        o.augment.depth_noise = true;
      else if (kind == "edge-holes")
        o.augment.edge_holes = true;
      else if (kind == "min-range")
        o.augment.min_range = true;
      else if (kind == "range-filter")
        o.augment.range_filter = true;
      else if (kind == "mirror")
        o.augment.mirror = true;
      else if (kind == "geometric")
        o.augment.geometric = true;
      else
        throw UsageError("--augment-changes: '" + kind +
                         "' is unknown (use photometric, white-balance, sensor, depth-gaps, "
                         "misregistration, depth-noise, edge-holes, min-range, range-filter, "
                         "mirror, geometric)");
    }
  }
  return o;
}

/// The model's training summary, for the terminal.
std::string training_summary(const Model& model, const ModelTrainingReport& report);

}  // namespace handseg::cli
