#pragma once
// Training points quantised once to <= 256 bins per feature and stored as uint8
// (the LightGBM / XGBoost idea): a node's split search is then a 256 x 2 class-count histogram.
// Bin edges are float values of the data, so a split at bin b is the raw test [v > edge_b] and
// prediction never bins.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "handseg/core/error.hpp"
#include "core/huge_page_allocator.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/core/random.hpp"
#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/forest_parameters.hpp"
#include "core/simd_level.hpp"

namespace handseg {

/// Reused buffers of sorted_distinct: a fresh pair per column was a third of the binning time
/// in page faults and zeroing (two 800 KB blocks a column at 200k points).
struct DistinctScratch {
  std::vector<std::uint32_t> keys, buffer;
};

/// The distinct values of v[0..n), ascending, into `out` (finite values; -0 and +0 count as
/// one). An LSD radix sort on the order-preserving integer image of each float, 3 passes of 11
/// bits: at 200k points x 229 columns std::sort was most of the binning time.
inline void sorted_distinct(const float* v, std::size_t n, DistinctScratch& scratch,
                            std::vector<float>& out) {
  std::vector<std::uint32_t>& keys = scratch.keys;
  std::vector<std::uint32_t>& buffer = scratch.buffer;
  if (keys.size() < n) keys.resize(n);
  if (buffer.size() < n) buffer.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = v[i] == 0.0f ? 0.0f : v[i];  // one zero
    std::uint32_t bits;
    std::memcpy(&bits, &x, 4);
    keys[i] = bits & 0x80000000u ? ~bits
                                 : bits | 0x80000000u;  // negative: reversed; positive: above them
  }
  std::uint32_t* from = keys.data();
  std::uint32_t* to = buffer.data();
  for (int shift = 0; shift < 32; shift += 11) {
    std::size_t count[2049] = {};
    for (std::size_t i = 0; i < n; ++i) ++count[((from[i] >> shift) & 2047u) + 1];
    for (std::size_t b = 1; b < 2049; ++b) count[b] += count[b - 1];
    for (std::size_t i = 0; i < n; ++i) to[count[(from[i] >> shift) & 2047u]++] = from[i];
    std::swap(from, to);
  }
  out.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && from[i] == from[i - 1]) continue;
    const std::uint32_t bits = from[i] & 0x80000000u ? from[i] & 0x7fffffffu : ~from[i];
    float x;
    std::memcpy(&x, &bits, 4);
    out.push_back(x);
  }
}

inline std::vector<float> sorted_distinct(const float* v, std::size_t n) {
  DistinctScratch scratch;
  std::vector<float> out;
  sorted_distinct(v, n, scratch, out);
  return out;
}

/// Bin edges per column from sample points: a column with at most max_bins distinct values
/// keeps each distinct value as an edge (exact thresholds); others get quantile edges.
inline std::vector<std::vector<float>> quantile_edges(const FeatureMatrix& sample,
                                                      std::size_t max_bins = 256, int threads = 0) {
  std::vector<std::vector<float>> all(sample.cols);
  parallel_ranges(sample.cols, threads, [&](std::size_t begin, std::size_t end) {
    DistinctScratch scratch;
    std::vector<float> values;
    for (std::size_t c = begin; c < end; ++c) {
      sorted_distinct(sample.column(c), sample.rows, scratch, values);
      std::vector<float>& edges = all[c];
      const std::size_t max_edges = max_bins - 1;
      if (values.size() <= max_bins) {
        if (!values.empty())
          edges.assign(values.begin(), values.end() - 1);  // v > value_i parts i from i + 1
      } else {
        for (std::size_t b = 1; b <= max_edges; ++b)
          edges.push_back(values[(b * values.size()) / (max_edges + 1) - 1]);
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
      }
    }
  });
  return all;
}

/// Rows of `x` for the quantiles: all of them, or `count` drawn by selection sampling, in order.
inline std::vector<std::size_t> subsample_rows(std::size_t rows, std::size_t count,
                                               std::uint64_t seed) {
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
    block_last_.resize(cols_ * 16);
    for (std::size_t c = 0; c < cols_; ++c) {
      if (edges_[c].size() > 255)
        detail::fail("binning: at most 255 edges per feature, not ", edges_[c].size());
      float* p = padded_.data() + c * 256;
      std::fill(p, p + 256, std::numeric_limits<float>::infinity());
      std::copy(edges_[c].begin(), edges_[c].end(), p);
      for (std::size_t b = 0; b < 16; ++b) block_last_[c * 16 + b] = p[16 * b + 15];
    }
  }

  /// Edges from a subsample of `x`, then every value binned.
  static BinnedMatrix build(const FeatureMatrix& x, const BinningParameters& parameters = {},
                            int threads = 0) {
    const std::vector<std::size_t> rows =
        subsample_rows(x.rows, parameters.subsample, parameters.seed);
    FeatureMatrix sample(rows.size(), x.cols);
    for (std::size_t c = 0; c < x.cols; ++c)
      for (std::size_t i = 0; i < rows.size(); ++i) sample.column(c)[i] = x.column(c)[rows[i]];
    BinnedMatrix m(x.rows, quantile_edges(sample, parameters.max_bins, threads));
    parallel_ranges(x.rows, threads, [&](std::size_t begin, std::size_t end) {
      m.set_rows(begin, end - begin,
                 [&](std::size_t r, std::size_t c) { return x.column(c)[begin + r]; });
    });
    return m;
  }

  /// Bins rows [first_row, first_row + count): value(r, c) gives row first_row + r, column c.
  /// Disjoint row ranges may be set from several threads. `kernel` (for tests) must run on this
  /// CPU; all give the same bins.
  template <class Value>
  void set_rows(std::size_t first_row, std::size_t count, Value&& value,
                detail::SimdLevel kernel = detail::best_simd_level()) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level()))
      detail::fail("binning: this CPU cannot run the requested SIMD kernel");
    std::vector<float> values(cols_);
    for (std::size_t r = 0; r < count; ++r) {
      for (std::size_t c = 0; c < cols_; ++c) values[c] = value(r, c);
      bin_row(kernel, values.data(), bins_.data() + (first_row + r) * cols_);
    }
  }

  /// The bin of v in column c: the number of edges below v, so bin > b exactly when v > edges[b].
  /// Two searches over the column's edges padded with +inf to 256: first among the last edges of
  /// its 16 blocks of 16 (one cache line per column, which stays in L1 while rows are binned),
  /// then inside the one block that holds the answer (and, for whole rows, SIMD compares of 16
  /// edges at a time: src/forest/simd_binning.hpp).
  std::uint8_t bin(std::size_t c, float v) const;

  /// A copy holding only the given columns, in that order.
  BinnedMatrix select_columns(const std::vector<std::uint16_t>& columns) const {
    std::vector<std::vector<float>> edges;
    for (auto c : columns) {
      if (c >= cols_) detail::fail("column ", c, " is out of range (", cols_, " columns)");
      edges.push_back(edges_[c]);
    }
    BinnedMatrix out(rows_, std::move(edges));
    for (std::size_t r = 0; r < rows_; ++r)
      for (std::size_t j = 0; j < columns.size(); ++j)
        out.bins_[r * out.cols_ + j] = bins_[r * cols_ + columns[j]];
    return out;
  }

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  const std::uint8_t* row(std::size_t r) const { return bins_.data() + r * cols_; }
  std::uint8_t at(std::size_t r, std::size_t c) const { return bins_[r * cols_ + c]; }
  const std::vector<float>& edges(std::size_t c) const { return edges_[c]; }
  std::size_t bytes() const { return bins_.size(); }

 private:
  // out[c] = the bin of values[c] for every column (src/forest/binned_matrix.cpp).
  void bin_row(detail::SimdLevel kernel, const float* values, std::uint8_t* out) const;

  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<std::uint8_t, detail::HugePageAllocator<std::uint8_t>>
      bins_;  // 1.57 GB at the thesis's scale
  std::vector<std::vector<float>> edges_;
  std::vector<float> padded_;      // per column: the edges, then +inf up to 256
  std::vector<float> block_last_;  // per column: padded_[16 b + 15] for the 16 blocks b
};

}  // namespace handseg
