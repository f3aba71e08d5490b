#include "handseg/forest/importance.hpp"

#include <gtest/gtest.h>

#include "forest/binned_matrix.hpp"

namespace handseg {

// (2.20) and Fig. 4.2 on hand-made per-tree scores.
TEST(Importance, NormalisesByTheL1NormAndScalesToTheMaximum) {
  const std::vector<std::vector<double>> per_tree = {{4, 0, -2, 2}, {2, 0, 0, 6}};
  const Importance imp = Importance::from_tree_scores(per_tree);
  // Sums (6, 0, -2, 8), L1 norm 16.
  EXPECT_DOUBLE_EQ(imp.normalized[0], 6.0 / 16);
  EXPECT_DOUBLE_EQ(imp.normalized[2], -2.0 / 16);
  EXPECT_DOUBLE_EQ(imp.scaled[3], 100.0);
  EXPECT_DOUBLE_EQ(imp.scaled[0], 75.0);
  // Spread: std over trees (population) times T / L1: feature 3 has scores 2 and 6 -> std 2.
  EXPECT_DOUBLE_EQ(imp.spread[3], 2.0 * 2 / 16);
  EXPECT_DOUBLE_EQ(imp.spread[1], 0.0);
  EXPECT_EQ(imp.top(2), (std::vector<std::uint16_t>{3, 0}));
}

TEST(BinnedMatrix, FewDistinctValuesAreExactEdges) {
  FeatureMatrix x(6, 1);
  const float values[] = {3, 1, 2, 3, 1, 5};
  std::copy(values, values + 6, x.column(0));
  const BinnedMatrix b = BinnedMatrix::build(x);
  EXPECT_EQ(b.edges(0), (std::vector<float>{1, 2, 3}));
  for (std::size_t r = 0; r < 6; ++r)
    for (std::size_t e = 0; e < 3; ++e)  // bin > e exactly when value > edge e
      EXPECT_EQ(b.at(r, 0) > e, values[r] > b.edges(0)[e]);
}

TEST(BinnedMatrix, ManyDistinctValuesGetQuantileEdges) {
  FeatureMatrix x(10000, 1);
  for (std::size_t r = 0; r < 10000; ++r) x.column(0)[r] = static_cast<float>((r * 7919) % 10000);
  const BinnedMatrix b = BinnedMatrix::build(x);
  ASSERT_EQ(b.edges(0).size(), 255u);
  std::vector<int> counts(256, 0);
  for (std::size_t r = 0; r < 10000; ++r) ++counts[b.at(r, 0)];
  for (int c : counts) EXPECT_NEAR(c, 10000 / 256.0, 2.0);  // equal-frequency bins
}

}  // namespace handseg
