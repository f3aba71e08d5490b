#pragma once
// Training a random forest on binned points (§2.4, §3.3; docs/forest.md): per node mtry distinct
// features, each with its optimal threshold by information gain (Shannon entropy), the best
// kept; stop at the maximum depth, below the minimum split size, or when pure.

#include <cstdint>
#include <vector>

#include "handseg/core/log.hpp"
#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/forest.hpp"
#include "handseg/forest/forest_parameters.hpp"
#include "handseg/forest/importance.hpp"

namespace handseg {

/// Binned training points: the library's own (src/forest/binned_matrix.hpp), made by
/// train(FeatureMatrix) and by the library's training pipelines.
class BinnedMatrix;

/// What training produced and measured.
struct TrainingResult {
  Forest forest;
  Importance importance;       // empty unless asked for
  double oob_accuracy = 0.0;   // majority of out-of-bag votes against the labels
  std::size_t oob_points = 0;  // points that were out of bag for at least one tree
  std::size_t points = 0;
  std::size_t skin_points = 0;
  double seconds = 0.0;
};

/// A forest retrained on the most important features of a first one (§3.3 (3.23)).
struct TopFeaturesResult {
  TrainingResult retrained;             // on the selected columns, with importance
  std::vector<std::uint16_t> selected;  // their column indices, most important first
  Importance full_importance;           // the first forest's, on every column
};

/// Whether training also measures each feature's importance: the out-of-bag permutation
/// importance (§2.4.2, (2.20)) costs a walk of every tree's out-of-bag points per feature.
enum class ImportanceMeasure { None, OutOfBagPermutation };

/// The binning a training with `p` uses: p.binning, its subsample's seed derived from p.seed.
BinningParameters binning_for(const ForestParameters& p);

class ForestTrainer {
 public:
  explicit ForestTrainer(ForestParameters parameters = {}, LogCallback log = {},
                         ProgressCallback progress = {})
      : parameters_(parameters), log_(std::move(log)), progress_(std::move(progress)) {}

  const ForestParameters& parameters() const { return parameters_; }

  /// Trains on binned points, measuring the importance as asked.
  TrainingResult train(const BinnedMatrix& x, const Labels& y,
                       ImportanceMeasure importance = ImportanceMeasure::None) const;

  /// Bins `x` (quantiles from a subsample) and trains.
  TrainingResult train(const FeatureMatrix& x, const Labels& y,
                       ImportanceMeasure importance = ImportanceMeasure::None) const;

  /// Trains with importance on every feature, keeps the k most important, retrains on those.
  TopFeaturesResult train_on_top_features(const BinnedMatrix& x, const Labels& y,
                                          std::size_t k) const;

  /// The in-bag points of tree `tree` (sorted; repeated under sampling with replacement).
  std::vector<std::uint32_t> in_bag(std::size_t points, std::size_t tree) const;

 private:
  ForestParameters parameters_;
  LogCallback log_;
  ProgressCallback progress_;
};

}  // namespace handseg
