#pragma once
// Training points quantised once to <= 256 bins per feature and stored column-major as uint8
// (the LightGBM / XGBoost idea): a node's split search is then a 256 x 2 class-count histogram.
// Bin edges are float values of the data, so a split at bin b is the raw test [v > edge_b] and
// prediction never bins.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "handseg/core/parallel.hpp"
#include "handseg/core/random.hpp"
#include "handseg/forest/feature_matrix.hpp"

namespace handseg {

struct BinningParameters {
  std::size_t max_bins = 256;       // at most 255 edges
  std::size_t subsample = 200000;   // points the quantiles are taken from
  std::uint64_t seed = 0x5eed;
};

/// Bin edges per column from sample points: a column with at most max_bins distinct values
/// keeps each distinct value as an edge (exact thresholds); others get quantile edges.
inline std::vector<std::vector<float>> quantile_edges(const FeatureMatrix& sample, std::size_t max_bins = 256,
                                                      int threads = 0) {
  std::vector<std::vector<float>> all(sample.cols);
  parallel_for(sample.cols, threads, [&](std::size_t c) {
    std::vector<float> values(sample.column(c), sample.column(c) + sample.rows);
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    std::vector<float>& edges = all[c];
    const std::size_t max_edges = max_bins - 1;
    if (values.size() <= max_bins) {
      if (!values.empty()) edges.assign(values.begin(), values.end() - 1);  // v > value_i parts i from i + 1
    } else {
      for (std::size_t b = 1; b <= max_edges; ++b) edges.push_back(values[(b * values.size()) / (max_edges + 1) - 1]);
      edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    }
  });
  return all;
}

/// Rows of `x` for the quantiles: all of them, or `count` drawn by selection sampling, in order.
inline std::vector<std::size_t> subsample_rows(std::size_t rows, std::size_t count, std::uint64_t seed) {
  std::vector<std::size_t> sample;
  Random random(seed);
  std::size_t needed = std::min(count, rows);
  sample.reserve(needed);
  for (std::size_t r = 0; r < rows && needed > 0; ++r)
    if (random.below(rows - r) < needed) {  // Knuth's Algorithm S
      sample.push_back(r);
      --needed;
    }
  return sample;
}

class BinnedMatrix {
 public:
  BinnedMatrix() = default;
  /// An all-zero matrix of `rows` points with the given edges per column; fill it with `set_column`.
  BinnedMatrix(std::size_t rows, std::vector<std::vector<float>> edges)
      : rows_(rows), cols_(edges.size()), bins_(rows * edges.size()), edges_(std::move(edges)) {}

  /// Edges from a subsample of `x`, then every value binned.
  static BinnedMatrix build(const FeatureMatrix& x, const BinningParameters& parameters = {}, int threads = 0) {
    const std::vector<std::size_t> rows = subsample_rows(x.rows, parameters.subsample, parameters.seed);
    FeatureMatrix sample(rows.size(), x.cols);
    for (std::size_t c = 0; c < x.cols; ++c)
      for (std::size_t i = 0; i < rows.size(); ++i) sample.column(c)[i] = x.column(c)[rows[i]];
    BinnedMatrix m(x.rows, quantile_edges(sample, parameters.max_bins, threads));
    parallel_for(x.cols, threads, [&](std::size_t c) { m.set_column(c, 0, x.column(c), x.rows); });
    return m;
  }

  /// Bins values[0..count) into rows [first_row, first_row + count) of column c.
  void set_column(std::size_t c, std::size_t first_row, const float* values, std::size_t count) {
    std::uint8_t* bins = bins_.data() + c * rows_ + first_row;
    const std::vector<float>& edges = edges_[c];
    for (std::size_t r = 0; r < count; ++r) bins[r] = bin_of(edges, values[r]);
  }

  /// Copies a whole column of bins (e.g. from another matrix with the same edges).
  void copy_bins(std::size_t c, const std::uint8_t* bins) {
    std::copy(bins, bins + rows_, bins_.data() + c * rows_);
  }

  /// The number of edges below v: bin_of(v) > b exactly when v > edges[b].
  static std::uint8_t bin_of(const std::vector<float>& edges, float v) {
    return static_cast<std::uint8_t>(std::lower_bound(edges.begin(), edges.end(), v) - edges.begin());
  }

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  const std::uint8_t* column(std::size_t c) const { return bins_.data() + c * rows_; }
  const std::vector<float>& edges(std::size_t c) const { return edges_[c]; }
  std::size_t bytes() const { return bins_.size(); }

 private:
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<std::uint8_t> bins_;
  std::vector<std::vector<float>> edges_;
};

}  // namespace handseg
