// Soft votes (Forest::probabilities): the mean over the trees of the skin share of the leaf a
// point reaches, the same from every walk kernel, thread count and input layout.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "handseg/forest/forest_trainer.hpp"
#include "support/synthetic_tables.hpp"

namespace handseg {
namespace {

// The straightforward soft vote: each tree walked node by node on its training nodes.
std::vector<float> reference_probabilities(const Forest& forest, const FeatureMatrix& x) {
  std::vector<float> out(x.rows);
  for (std::size_t r = 0; r < x.rows; ++r) {
    double sum = 0.0;
    for (const Tree& tree : forest.trees()) {
      std::size_t i = 0;
      while (!tree.nodes[i].is_leaf())
        i = x.column(tree.nodes[i].feature)[r] > tree.nodes[i].threshold ? tree.nodes[i].right
                                                                         : i + 1;
      sum += tree.nodes[i].skin_share();
    }
    out[r] = static_cast<float>(sum / static_cast<double>(forest.tree_count()));
  }
  return out;
}

TEST(Probabilities, AreTheMeanSkinShareOfEachTreesLeaf) {
  auto train = testing::informative_table(4000, 3, 6, 21, 0.15);
  const auto test = testing::informative_table(777, 3, 6, 22);
  ForestParameters p;
  p.trees = 15;
  p.max_depth = 6;  // shallow trees: their leaves mix both classes
  p.threads = 2;
  Forest forest = ForestTrainer(p).train(train.x, train.y).forest;

  std::size_t mixed = 0;
  for (const Tree& tree : forest.trees())
    for (const TreeNode& n : tree.nodes) {
      if (!n.is_leaf()) continue;
      mixed += n.skin_share() > 0.f && n.skin_share() < 1.f;
      // The majority class is the share's side of one half (a tie is non-skin).
      EXPECT_EQ(n.leaf_class(), n.skin_share() > 0.5f ? 1 : 0) << "share " << n.skin_share();
    }
  ASSERT_GT(mixed, 0u) << "the test needs leaves of both classes";

  const std::vector<float> expected = reference_probabilities(forest, test.x);
  std::vector<float> rows(test.x.rows * test.x.cols);
  for (std::size_t c = 0; c < test.x.cols; ++c)
    for (std::size_t r = 0; r < test.x.rows; ++r) rows[r * test.x.cols + c] = test.x.column(c)[r];
  for (const Forest::WalkKernel kernel :
       {Forest::WalkKernel::Scalar, Forest::WalkKernel::Avx2, Forest::WalkKernel::Avx512}) {
    if (!forest.can_walk_with(kernel)) continue;
    forest.select_walk(kernel);
    for (const int threads : {1, 2}) {
      EXPECT_EQ(forest.probabilities(test.x, threads), expected) << "kernel " << int(kernel);
      std::vector<float> by_rows(test.x.rows, -1.f);
      forest.probabilities_of_rows(rows.data(), test.x.rows, by_rows.data(), threads);
      EXPECT_EQ(by_rows, expected) << "kernel " << int(kernel);
    }
  }
  // Soft votes tell the points apart more finely than the 16 vote counts do.
  const std::vector<std::uint8_t> votes = forest.votes(test.x);
  std::vector<float> distinct = expected;
  std::sort(distinct.begin(), distinct.end());
  EXPECT_GT(std::unique(distinct.begin(), distinct.end()) - distinct.begin(), 16);
  for (std::size_t r = 0; r < test.x.rows; ++r) {
    ASSERT_GE(expected[r], 0.f);
    ASSERT_LE(expected[r], 1.f);
    // A point every tree sends to skin has a soft vote above one half, and one none does below.
    if (votes[r] == p.trees) {
      EXPECT_GT(expected[r], 0.5f);
    }
    if (votes[r] == 0) {
      EXPECT_LE(expected[r], 0.5f);
    }
  }
}

TEST(Probabilities, ALeafHoldsTheShareOfItsTrainingPoints) {
  // Trees that cannot split, each on all the points: every point's soft vote is the share of
  // skin points in the whole table.
  auto t = testing::informative_table(1000, 2, 2, 5);
  ForestParameters p;
  p.trees = 4;
  p.sample_fraction = 1.0;
  p.min_samples_split = 5000;
  p.threads = 1;
  const Forest forest = ForestTrainer(p).train(t.x, t.y).forest;
  std::size_t skin = 0;
  for (auto label : t.y) skin += label;
  ASSERT_GT(skin, 0u);
  ASSERT_LT(skin, t.y.size());
  const float share = static_cast<float>(skin) / 1000.f;
  for (const float probability : forest.probabilities(t.x)) ASSERT_EQ(probability, share);
}

}  // namespace
}  // namespace handseg
