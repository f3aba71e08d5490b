#pragma once
// Training a segmentation model on data-set sessions (§3.3, §4; docs/forest.md): training points
// per image, their features, the forest, the importance, the 60-feature subset, and the threshold
// chosen on the training set.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/log.hpp"
#include "handseg/features/feature_choice.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/forest/forest_parameters.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/model.hpp"
#include "handseg/labeling/training_points.hpp"
#include "handseg/pipeline/evaluate_model.hpp"
#include "handseg/pipeline/frame_changes.hpp"

namespace handseg {

struct ModelTrainingOptions {
  FeatureChoice features = FeatureChoice::all();  // groups, index ranges, names (docs/features.md)
  std::size_t subset =
      0;             // > 0: train on the chosen features, keep the top N by importance, retrain
  bool roi = false;  // draw training points inside each image's RoI (experiment RoI)
  TrainingPointParameters points;  // 1000 + 1000 per image
  ForestParameters forest;         // Tab. 3.6
  GaborBank::Parameters gabor;
  DepthDifference::Parameters depth;
  // Extractors written outside the library (docs/custom-features.md): their features follow
  // the 229, are chosen like them ("both" takes them too) and are saved with the model.
  std::vector<std::shared_ptr<const Extractor>> extractors;
  // Each frame's colors balanced before its features, in training and in every segmentation
  // of the model (features/color_constancy.hpp); none by default.
  std::optional<ShadesOfGray> color_constancy;
  // Every frame the model segments has its colors smoothed by a Gaussian of this sigma (pixels)
  // before its features, averaging out a dim room's camera noise; the training frames are used
  // as recorded (features/color_smoothing.hpp, docs/features.md). 0: none.
  double color_smoothing_px = 0.0;
  // Every session's depth probes are applied at its own focal length, normalised to this one
  // (the model stores it), so sessions of different cameras and resolutions train one model.
  double reference_focal_px = kReferenceFocalPx;
  GroundTruth ground_truth = GroundTruth::Mask;
  bool choose_threshold = true;  // score the training set to choose the skin threshold (§4)
  // The model's skin threshold, given (e.g. the best on held-out people, found by
  // scripts/cross-validate-sessions.sh), instead of one chosen on the training set.
  std::optional<int> skin_threshold;
  bool post_filter = false;          // also choose the post-filter's threshold
  std::size_t threshold_images = 0;  // images scored to choose it (0: all)
  std::uint64_t seed = 1;            // training points
  // Changed copies of every training image (light, white balance, camera noise, depth holes,
  // misregistration, mirror; docs/augmentation.md), each with its own training points.
  AugmentationOptions augment;
  // A depth model also gets a forest for the pixels without valid depth (Model::no_depth): the
  // same recipe on the chosen color and texture features alone, trained on every labelled pixel.
  bool no_depth_forest = false;
  // The no-depth forest keeps this many of its color and texture features, the most important
  // (0: as many as `subset`, or every one without a subset; never more than there are). Its
  // features cost a frame's time as the main forest's do: a subset of 150 of the 229 leaves it
  // all 129, the 48 Gabor planes among them (docs/default-model.md).
  std::size_t no_depth_subset = 0;
  // A depth model keeps the depth registration of its training frames as recorded (the 10th to
  // 90th percentile of their depth's offsets against the color), and a frame it segments whose
  // depth lies further off has it moved back into that range (features/depth_registration.hpp,
  // docs/features.md). Needs 10 frames whose offset can be told; none otherwise.
  bool depth_registration = true;
};

struct ModelTrainingReport {
  std::size_t images = 0;  // training images, augmented copies included
  std::size_t points = 0;
  std::size_t skin_points = 0;
  std::size_t short_images = 0;  // images with fewer points than asked
  double oob_accuracy = 0;
  double training_f1 = 0;  // mean F1 on the training set at the chosen threshold
  Evaluation training_evaluation;
  Importance full_importance;  // importance of every chosen feature before the subset
  std::vector<std::uint16_t> full_selection;
  double extract_seconds = 0, train_seconds = 0, threshold_seconds = 0;
  double no_depth_seconds = 0;        // the no-depth forest, all its steps
  std::size_t registered_images = 0;  // training images whose depth offset could be told
};

Model train_model(const std::vector<Session>& sessions, const ModelTrainingOptions& options,
                  const LogCallback& log = {}, const ProgressCallback& progress = {},
                  ModelTrainingReport* report = nullptr);

}  // namespace handseg
