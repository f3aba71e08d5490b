// Every walk this CPU runs (scalar, AVX2, AVX-512) gives the same votes and early-exit
// decisions, on tables of several widths (the SIMD nodes pack the feature in as many bits as
// the width needs) and point counts that are not multiples of the SIMD blocks.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "handseg/forest/forest_trainer.hpp"
#include "support/forest_walks.hpp"
#include "support/synthetic_tables.hpp"

namespace handseg {
namespace {

std::vector<float> row_major(const FeatureMatrix& x) {
  std::vector<float> rows(x.rows * x.cols);
  for (std::size_t c = 0; c < x.cols; ++c)
    for (std::size_t r = 0; r < x.rows; ++r) rows[r * x.cols + c] = x.column(c)[r];
  return rows;
}

TEST(WalkKernel, EveryKernelGivesTheScalarVotesAndDecisions) {
  const Forest::WalkKernel simd[] = {Forest::WalkKernel::Avx2, Forest::WalkKernel::Avx512};
  int kernels_compared = 0;
  for (const std::size_t noise : {5u, 300u}) {  // 4 and 9 bits of feature
    auto train = testing::informative_table(3000, 4, noise, 11);
    auto test = testing::informative_table(1013, 4, noise, 12);
    // Values on a coarse grid: many equal a split's threshold, where > and >= differ.
    for (FeatureMatrix* x : {&train.x, &test.x})
      for (std::size_t c = 0; c < x->cols; ++c)
        for (std::size_t r = 0; r < x->rows; ++r)
          x->column(c)[r] = std::round(x->column(c)[r] * 2.f) / 2.f;
    Forest forest = testing::scalar_forest(train.x, train.y, 25);
    const std::vector<std::uint8_t> expected = forest.votes(test.x, 2);
    const std::vector<float> rows = row_major(test.x);
    int spread = 0;
    for (std::size_t i = 1; i < expected.size(); ++i) spread |= expected[i] != expected[0];
    ASSERT_TRUE(spread) << "the test needs points with different votes";
    for (const Forest::WalkKernel kernel : simd) {
      if (!forest.can_walk_with(kernel)) continue;
      forest.select_walk(kernel);
      ++kernels_compared;
      EXPECT_EQ(forest.votes(test.x, 2), expected);
      std::vector<std::uint8_t> by_rows(test.x.rows);
      forest.votes_of_rows(rows.data(), test.x.rows, by_rows.data(), 1);
      EXPECT_EQ(by_rows, expected);
      const std::size_t n = test.x.rows;
      std::vector<std::uint8_t> skin(n), votes(n);
      std::vector<std::uint32_t> active(n);
      for (const int threshold : {0, 7, 12, 24}) {
        forest.decide(n, threshold, skin.data(), votes.data(), active.data(), rows.data(),
                      test.x.cols);
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(skin[i], expected[i] > threshold ? 1 : 0)
              << "point " << i << ", threshold " << threshold;
      }
    }
  }
  if (kernels_compared == 0) GTEST_SKIP() << "this CPU runs the scalar walk only";
}

// Column-major blocks of 2^5 and 2^6 points (feature f of point i at block[(f << shift) + i], as
// the segmenter's tiles are) give every kernel the votes and decisions of the row-major table:
// blocks of 64 walk by the tile walk (node by node, the block's points as a mask) and by the
// lock-step walk, with early exit at several thresholds. Values on a coarse grid, as above.
// Unrelated rows make the tile walk hand over to the lock-step walk after its first trees; rows in
// runs of 16 copies (like neighbouring pixels) keep it to the end.
class ColumnMajorBlocks : public ::testing::TestWithParam<bool> {};

TEST_P(ColumnMajorBlocks, GiveTheRowMajorVotes) {
  auto train = testing::informative_table(3000, 4, 300, 21);
  auto test = testing::informative_table(1013, 4, 300, 22);
  for (FeatureMatrix* x : {&train.x, &test.x})
    for (std::size_t c = 0; c < x->cols; ++c)
      for (std::size_t r = 0; r < x->rows; ++r)
        x->column(c)[r] = std::round(x->column(c)[r] * 2.f) / 2.f;
  if (GetParam()) {
    FeatureMatrix runs(test.x.rows, test.x.cols);
    for (std::size_t c = 0; c < test.x.cols; ++c)
      for (std::size_t r = 0; r < test.x.rows; ++r) runs.column(c)[r] = test.x.column(c)[r / 16];
    test.x = runs;
  }
  Forest forest = testing::scalar_forest(train.x, train.y, 25);
  const std::vector<std::uint8_t> expected = forest.votes(test.x, 2);
  const std::size_t n = test.x.rows;
  const int tile_walks = testing::for_each_walk(forest, [&](const std::string& walk) {
    for (const unsigned shift : {5u, 6u}) {
      const std::size_t block = std::size_t{1} << shift;
      const std::string what = walk + ", blocks of " + std::to_string(block);
      std::vector<std::uint8_t> votes(n, 0), skin(block), scratch(block);
      std::vector<std::uint32_t> active(block);
      std::vector<float> values;
      for (std::size_t first = 0; first < n; first += block) {
        const std::size_t k = std::min(block, n - first);
        testing::copy_block(test.x, first, k, block, values);
        forest.walk_all(values.data(), 1, k, votes.data() + first, shift);
        for (const int threshold : {0, 7, 12, 24, 25}) {
          forest.decide(k, threshold, skin.data(), scratch.data(), active.data(), values.data(), 1,
                        shift);
          for (std::size_t i = 0; i < k; ++i)
            ASSERT_EQ(skin[i], expected[first + i] > threshold ? 1 : 0)
                << "point " << first + i << ", threshold " << threshold << ", " << what;
        }
      }
      EXPECT_EQ(votes, expected) << what;
    }
  });
  if (tile_walks == 0) GTEST_SKIP() << "this CPU runs the scalar walk only";
}
INSTANTIATE_TEST_SUITE_P(WalkKernel, ColumnMajorBlocks, ::testing::Values(false, true),
                         [](const auto& info) {
                           return info.param ? "InRunsOfCopies" : "OfUnrelatedRows";
                         });

// A node packs feature and right child in 32 bits; a forest too wide for that walks scalar.
TEST(WalkKernel, AForestThatDoesNotPackWalksScalar) {
  Tree tree;
  tree.nodes = {{0.f, 4, 0, 0},
                {0.f, 3, 1, 0},
                {0.f, 0, TreeNode::kLeaf, 0},
                {0.f, 1, TreeNode::kLeaf, 0},
                {0.f, 1, TreeNode::kLeaf, 0}};
  Forest forest({tree}, std::size_t{1} << 30);  // 30 bits of feature leave 2 for 5 nodes
  EXPECT_EQ(forest.walk_kernel(), Forest::WalkKernel::Scalar);
  EXPECT_TRUE(forest.can_walk_with(Forest::WalkKernel::Scalar));
  for (const auto kernel : {Forest::WalkKernel::Avx2, Forest::WalkKernel::Avx512}) {
    EXPECT_FALSE(forest.can_walk_with(kernel));
    EXPECT_THROW(forest.select_walk(kernel), Error);
  }
  // A chain too long for 32 bits next to 2^20 features' 20 (4201 nodes need 13): the wide nodes'
  // walk gives each point the leaf it reaches.
  const std::size_t features = std::size_t{1} << 20;
  Tree chain;
  const std::uint32_t splits = 2100;
  for (std::uint32_t j = 0; j < splits; ++j) {
    chain.nodes.push_back({0.5f, 2 * j + 2, static_cast<std::uint16_t>(j * 31 % 65000), 0});
    chain.nodes.push_back({0.f, j % 2, TreeNode::kLeaf, 0});  // left of split j: class j % 2
  }
  chain.nodes.push_back({0.f, 1, TreeNode::kLeaf, 0});  // the end of the chain: class 1
  const Forest wide({chain, chain}, features);
  EXPECT_EQ(wide.walk_kernel(), Forest::WalkKernel::Scalar);
  std::vector<float> rows(3 * features, 1.f);    // point 0 walks to the end
  rows[features + 1001 * 31 % 65000] = 0.f;      // point 1 leaves left at split 1001: class 1
  rows[2 * features + 1000 * 31 % 65000] = 0.f;  // point 2 at split 1000: class 0
  std::vector<std::uint8_t> votes(3);
  wide.votes_of_rows(rows.data(), 3, votes.data(), 1);
  EXPECT_EQ(votes, (std::vector<std::uint8_t>{2, 2, 0}));

  // The same tree over two features packs: it walks scalar only on a CPU without AVX2.
  const Forest narrow({tree}, 2);
  EXPECT_EQ(narrow.walk_kernel() == Forest::WalkKernel::Scalar,
            !narrow.can_walk_with(Forest::WalkKernel::Avx2));
}

}  // namespace
}  // namespace handseg
