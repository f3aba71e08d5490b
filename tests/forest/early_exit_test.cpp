// EarlyExit: the exact rule is the old one (a side no vote left can change), the rule at a risk
// settles sooner and never against a side the exact rule already knows, and Forest::decide with
// it agrees with the thresholded votes but on a few points near the threshold, with every
// kernel and walk.

#include "handseg/forest/early_exit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "handseg/forest/forest_trainer.hpp"
#include "support/error_of.hpp"
#include "support/forest_walks.hpp"
#include "support/synthetic_tables.hpp"

namespace handseg {
namespace {

TEST(EarlyExit, TheExactRuleSettlesWhatNoVoteLeftCanChange) {
  const EarlyExit exact = EarlyExit::exact(60, 40);
  EXPECT_EQ(exact.threshold(), 40);
  for (int left = 0; left <= 60; ++left) {
    EXPECT_EQ(exact.yes_at(left), 41);
    EXPECT_EQ(exact.no_at(left), left <= 40 ? 40 - left : -1);
  }
  const std::vector<EarlyExit> all = EarlyExit::for_every_threshold(60, 0.0);
  ASSERT_EQ(all.size(), 61u);
  for (int left = 0; left <= 60; ++left) {
    EXPECT_EQ(all[40].no_at(left), exact.no_at(left));
    EXPECT_EQ(all[40].yes_at(left), exact.yes_at(left));
  }
}

TEST(EarlyExit, AtARiskSettlesSoonerNeverAgainstTheExactRule) {
  const int trees = 60;
  const std::vector<EarlyExit> low = EarlyExit::for_every_threshold(trees, 0.01);
  const std::vector<EarlyExit> high = EarlyExit::for_every_threshold(trees, 0.05);
  for (int t = 0; t <= trees; ++t) {
    const EarlyExit exact = EarlyExit::exact(trees, t);
    for (int left = 0; left <= trees; ++left) {
      const EarlyExit& r = high[static_cast<std::size_t>(t)];
      EXPECT_GE(r.no_at(left), exact.no_at(left)) << t << " " << left;
      EXPECT_LE(r.yes_at(left), exact.yes_at(left)) << t << " " << left;
      EXPECT_LT(r.no_at(left), r.yes_at(left)) << t << " " << left;
      EXPECT_LE(r.no_at(left), t) << "a point settled outside has no more than the threshold";
      // A larger risk settles at least as soon.
      EXPECT_LE(low[static_cast<std::size_t>(t)].no_at(left), r.no_at(left));
      EXPECT_GE(low[static_cast<std::size_t>(t)].yes_at(left), r.yes_at(left));
    }
  }
  // At 40 of 60: after 10 trees that all voted hand the point is inside, after 10 that all voted
  // no hand outside; the exact rule needs 41 and 20 trees.
  EXPECT_LE(high[40].yes_at(50), 10);
  EXPECT_GE(high[40].no_at(50), 0);
  EXPECT_EQ(EarlyExit::exact(trees, 40).no_at(50), -1);
}

TEST(EarlyExit, BadRulesAreRefusedByName) {
  EXPECT_NE(testing::error_of([] {
              EarlyExit::for_every_threshold(60, 0.5);
            }).find("a risk of 0.5 is not in [0, 0.5)"),
            std::string::npos);
  EXPECT_NE(testing::error_of([] { EarlyExit::exact(0, 0); }).find("0 trees"), std::string::npos);
  EXPECT_NE(testing::error_of([] { EarlyExit::exact(10, -1); }).find("threshold -1"),
            std::string::npos);
}

// Column-major blocks of 64 points through every kernel, the tile walk and the lock-step walk.
TEST(EarlyExit, DecideAtARiskAgreesWithTheVotesButNearTheThreshold) {
  auto train = testing::informative_table(3000, 4, 300, 31);
  auto test = testing::informative_table(2000, 4, 300, 32);
  Forest forest = testing::scalar_forest(train.x, train.y, 40);
  const std::vector<std::uint8_t> expected = forest.votes(test.x, 2);
  const std::size_t n = test.x.rows, block = 64;
  const std::vector<EarlyExit> rules = EarlyExit::for_every_threshold(40, 0.05);
  testing::for_each_walk(forest, [&](const std::string& what) {
    for (const int threshold : {10, 20, 30}) {
      std::vector<std::uint8_t> skin(block), scratch(block);
      std::vector<std::uint32_t> active(block);
      std::vector<float> values;
      std::size_t differ = 0, near = 0;
      for (std::size_t first = 0; first < n; first += block) {
        const std::size_t k = std::min(block, n - first);
        testing::copy_block(test.x, first, k, block, values);
        forest.decide(k, rules[static_cast<std::size_t>(threshold)], skin.data(), scratch.data(),
                      active.data(), values.data(), 1, 6);
        for (std::size_t i = 0; i < k; ++i) {
          const int v = expected[first + i];
          const int exact = v > threshold ? 1 : 0;
          // Unanimous trees are never settled against their side.
          if (v == 0 || v == 40) {
            ASSERT_EQ(skin[i], exact) << "point " << first + i << ", " << what;
          }
          differ += skin[i] != exact;
          near += std::abs(v - threshold) <= 4;
        }
      }
      // The table is noisy (about a third of its points lie within 4 votes of 20): the rule
      // may err on the points near the threshold, and rarely does.
      EXPECT_GT(differ, 0u) << "the rule settles at a risk, not exactly";
      EXPECT_LE(differ, near / 4) << "threshold " << threshold << ", " << what;
    }
  });
}

// A rule at a risk settles a point at other trees in the tile walk and in the lock-step walk, so
// the walk a tile takes must depend on the tile alone: after a tile of unrelated points (which
// sends the tiles after it to the lock-step walk when the rule is exact) a tile's decisions are
// those it gets first.
TEST(EarlyExit, DecisionsAtARiskDoNotDependOnTheTilesBefore) {
  auto train = testing::informative_table(3000, 4, 300, 41);
  auto test = testing::informative_table(2048, 4, 300, 42);
  Forest forest = testing::scalar_forest(train.x, train.y, 40);
  const std::vector<EarlyExit> rules = EarlyExit::for_every_threshold(40, 0.05);
  const std::size_t block = 64;
  // Coherent tiles: 4 points of the table, 16 copies each, as neighbouring pixels are.
  FeatureMatrix runs(test.x.rows, test.x.cols);
  for (std::size_t c = 0; c < test.x.cols; ++c)
    for (std::size_t r = 0; r < test.x.rows; ++r) runs.column(c)[r] = test.x.column(c)[r / 16];
  int tile_walks = testing::for_each_walk(forest, [&](const std::string& what) {
    std::vector<std::uint8_t> skin(block), again(block), scratch(block);
    std::vector<std::uint32_t> active(block);
    std::vector<float> values, unrelated;
    for (std::size_t first = 0; first + block <= runs.rows; first += block) {
      testing::copy_block(runs, first, block, block, values);
      forest.decide(block, rules[20], skin.data(), scratch.data(), active.data(), values.data(), 1,
                    6);
      testing::copy_block(test.x, (first + 7 * block) % (test.x.rows - block), block, block,
                          unrelated);
      forest.decide(block, rules[20], again.data(), scratch.data(), active.data(), unrelated.data(),
                    1, 6);
      forest.decide(block, rules[20], again.data(), scratch.data(), active.data(), values.data(), 1,
                    6);
      ASSERT_EQ(again, skin) << "tile at " << first << ", " << what;
    }
  });
  if (tile_walks == 0) GTEST_SKIP() << "this CPU runs the scalar walk only";
}

}  // namespace
}  // namespace handseg
