#pragma once
// Training points quantised once to <= 256 bins per feature and stored as uint8
// (the LightGBM / XGBoost idea): a node's split search is then a 256 x 2 class-count histogram.
// Bin edges are float values of the data, so a split at bin b is the raw test [v > edge_b] and
// prediction never bins.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "handseg/core/error.hpp"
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

/// Binned points, row-major: a point's bins are adjacent, so the mtry features a node tests of
/// one point sit in a few cache lines (column-major would cost one cache miss per feature once
/// nodes are small and their points scattered; docs/forest.md has the measurement).
class BinnedMatrix {
 public:
  BinnedMatrix() = default;
  /// An all-zero matrix of `rows` points with the given edges (at most 255) per column.
  BinnedMatrix(std::size_t rows, std::vector<std::vector<float>> edges)
      : rows_(rows), cols_(edges.size()), bins_(rows * edges.size()), edges_(std::move(edges)) {
    padded_.resize(cols_ * 256);
    for (std::size_t c = 0; c < cols_; ++c) {
      if (edges_[c].size() > 255) detail::fail("binning: at most 255 edges per feature, not ", edges_[c].size());
      float* p = padded_.data() + c * 256;
      std::fill(p, p + 256, std::numeric_limits<float>::infinity());
      std::copy(edges_[c].begin(), edges_[c].end(), p);
    }
  }

  /// Edges from a subsample of `x`, then every value binned.
  static BinnedMatrix build(const FeatureMatrix& x, const BinningParameters& parameters = {}, int threads = 0) {
    const std::vector<std::size_t> rows = subsample_rows(x.rows, parameters.subsample, parameters.seed);
    FeatureMatrix sample(rows.size(), x.cols);
    for (std::size_t c = 0; c < x.cols; ++c)
      for (std::size_t i = 0; i < rows.size(); ++i) sample.column(c)[i] = x.column(c)[rows[i]];
    BinnedMatrix m(x.rows, quantile_edges(sample, parameters.max_bins, threads));
    parallel_ranges(x.rows, threads, [&](std::size_t begin, std::size_t end) {
      m.set_rows(begin, end - begin, [&](std::size_t r, std::size_t c) { return x.column(c)[begin + r]; });
    });
    return m;
  }

  /// Bins rows [first_row, first_row + count): value(r, c) gives row first_row + r, column c.
  /// Disjoint row ranges may be set from several threads.
  template <class Value>
  void set_rows(std::size_t first_row, std::size_t count, Value&& value) {
    for (std::size_t r = 0; r < count; ++r) {
      std::uint8_t* row = bins_.data() + (first_row + r) * cols_;
      for (std::size_t c = 0; c < cols_; ++c) row[c] = bin(c, value(r, c));
    }
  }

  /// The bin of v in column c: the number of edges below v, so bin > b exactly when v > edges[b].
  /// A branch-free search over the column's edges padded with +inf to 256.
  std::uint8_t bin(std::size_t c, float v) const {
    const float* p = padded_.data() + c * 256;
    std::size_t at = 0;
    for (std::size_t step = 128; step > 0; step /= 2) at += p[at + step - 1] < v ? step : 0;
    return static_cast<std::uint8_t>(at);
  }

  /// A copy holding only the given columns, in that order.
  BinnedMatrix select_columns(const std::vector<std::uint16_t>& columns) const {
    std::vector<std::vector<float>> edges;
    for (auto c : columns) {
      if (c >= cols_) detail::fail("column ", c, " is out of range (", cols_, " columns)");
      edges.push_back(edges_[c]);
    }
    BinnedMatrix out(rows_, std::move(edges));
    for (std::size_t r = 0; r < rows_; ++r)
      for (std::size_t j = 0; j < columns.size(); ++j) out.bins_[r * out.cols_ + j] = bins_[r * cols_ + columns[j]];
    return out;
  }

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  const std::uint8_t* row(std::size_t r) const { return bins_.data() + r * cols_; }
  std::uint8_t at(std::size_t r, std::size_t c) const { return bins_[r * cols_ + c]; }
  const std::vector<float>& edges(std::size_t c) const { return edges_[c]; }
  std::size_t bytes() const { return bins_.size(); }

 private:
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<std::uint8_t> bins_;
  std::vector<std::vector<float>> edges_;
  std::vector<float> padded_;
};

}  // namespace handseg
