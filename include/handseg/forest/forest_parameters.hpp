#pragma once
// Training parameters; the defaults are the thesis's (Tab. 3.6).

#include <cmath>
#include <cstdint>

namespace handseg {

/// How the training points are binned before the forest is grown (docs/forest.md): per column,
/// bin edges at the quantiles of a subsample of the points, at most max_bins bins.
struct BinningParameters {
  std::size_t max_bins = 256;      // at most 255 edges
  std::size_t subsample = 200000;  // points the quantiles are taken from
  std::uint64_t seed = 0x5eed;     // which points; a training derives it from its own seed
};

struct ForestParameters {
  int trees = 60;
  int max_depth = 20;                  // the root is depth 0
  std::size_t min_samples_split = 10;  // a node with fewer points is a leaf
  int features_per_node = 0;           // mtry; 0 means floor(sqrt(d))
  double sample_fraction = 0.6;        // points per tree
  bool with_replacement = false;       // false: drawn without replacement (docs/method.md)
  std::uint64_t seed = 1;
  int threads = 0;            // 0: every core
  BinningParameters binning;  // its seed is derived from `seed` (binning_for)
  /// Out-of-bag points per tree used for permutation importance (0: all of them).
  std::size_t importance_max_oob = 200000;

  int mtry(std::size_t feature_count) const {
    if (features_per_node > 0)
      return std::min<int>(features_per_node, static_cast<int>(feature_count));
    return std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(feature_count)))));
  }
};

}  // namespace handseg
