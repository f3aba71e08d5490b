#pragma once
// Out-of-bag permutation importance (§2.4.2, (2.20)).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace handseg {

/// Importance of each feature of a forest, from per-tree scores w_{m,l} = n_correct - n_correct_m.
struct Importance {
  std::vector<double> normalized;  // (2.20): sum_l w_l / ||sum_l w_l||_1
  std::vector<double> scaled;      // Fig. 4.2: normalized / max(normalized) * 100 (percent)
  std::vector<double> spread;      // std over trees of w_{m,l}, on the scale of `normalized`

  bool empty() const { return normalized.empty(); }

  /// From per-tree scores per_tree[l][m].
  static Importance from_tree_scores(const std::vector<std::vector<double>>& per_tree) {
    Importance out;
    if (per_tree.empty()) return out;
    const std::size_t d = per_tree.front().size();
    const double trees = static_cast<double>(per_tree.size());
    std::vector<double> sum(d, 0.0), sum_sq(d, 0.0);
    for (const auto& w : per_tree)
      for (std::size_t m = 0; m < d; ++m) {
        sum[m] += w[m];
        sum_sq[m] += w[m] * w[m];
      }
    double l1 = 0.0;
    for (double s : sum) l1 += std::abs(s);
    const double norm = l1 > 0.0 ? 1.0 / l1 : 0.0;
    out.normalized.resize(d);
    out.spread.resize(d);
    for (std::size_t m = 0; m < d; ++m) {
      out.normalized[m] = sum[m] * norm;
      const double mean = sum[m] / trees;
      const double variance = std::max(0.0, sum_sq[m] / trees - mean * mean);
      out.spread[m] = std::sqrt(variance) * trees * norm;
    }
    const double top = d ? *std::max_element(out.normalized.begin(), out.normalized.end()) : 0.0;
    out.scaled.resize(d);
    for (std::size_t m = 0; m < d; ++m)
      out.scaled[m] = top > 0.0 ? 100.0 * out.normalized[m] / top : 0.0;
    return out;
  }

  /// The k most important features, most important first (ties: lower index first).
  std::vector<std::uint16_t> top(std::size_t k) const {
    std::vector<std::uint16_t> order(normalized.size());
    std::iota(order.begin(), order.end(), std::uint16_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::uint16_t a, std::uint16_t b) {
      return normalized[a] > normalized[b];
    });
    order.resize(std::min(k, order.size()));
    return order;
  }
};

}  // namespace handseg
