#pragma once
// Tabular data made in code for forest tests.

#include "handseg/core/random.hpp"
#include "handseg/forest/feature_matrix.hpp"

namespace handseg::testing {

struct Table {
  FeatureMatrix x;
  Labels y;
};

/// `informative` features decide the label through a noisy linear rule; the rest are noise.
inline Table informative_table(std::size_t rows, std::size_t informative, std::size_t noise,
                               std::uint64_t seed, double label_noise = 0.05) {
  Random random(seed);
  Table t{FeatureMatrix(rows, informative + noise), Labels(rows)};
  for (std::size_t r = 0; r < rows; ++r) {
    double score = 0.0;
    for (std::size_t c = 0; c < informative + noise; ++c) {
      const double v = random.normal();
      t.x.column(c)[r] = static_cast<float>(v);
      if (c < informative) score += v * (1.0 + static_cast<double>(c));
    }
    bool label = score > 0.0;
    if (random.uniform() < label_noise) label = !label;
    t.y[r] = label ? 1 : 0;
  }
  return t;
}

/// Two features on the grid k / 100, k = 0..99; the label is a boolean function of
/// (x0 > 0.5, x1 > 0.5). With 100 distinct values every threshold is an exact bin edge.
template <class Rule>
Table boolean_table(std::size_t rows, std::uint64_t seed, Rule rule) {
  Random random(seed);
  Table t{FeatureMatrix(rows, 2), Labels(rows)};
  for (std::size_t r = 0; r < rows; ++r) {
    const double a = static_cast<double>(random.below(100)) / 100.0,
                 b = static_cast<double>(random.below(100)) / 100.0;
    t.x.column(0)[r] = static_cast<float>(a);
    t.x.column(1)[r] = static_cast<float>(b);
    t.y[r] = rule(a > 0.5, b > 0.5) ? 1 : 0;
  }
  return t;
}

inline double accuracy(const std::vector<std::uint8_t>& votes, const Labels& y, int trees) {
  std::size_t correct = 0;
  for (std::size_t i = 0; i < y.size(); ++i) correct += ((votes[i] * 2 > trees) ? 1 : 0) == y[i];
  return static_cast<double>(correct) / static_cast<double>(y.size());
}

}  // namespace handseg::testing
