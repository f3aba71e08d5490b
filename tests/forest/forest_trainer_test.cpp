#include "handseg/forest/forest_trainer.hpp"

#include "forest/binned_matrix.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "handseg/io/model_file.hpp"
#include "support/synthetic_tables.hpp"

namespace handseg {

using testing::accuracy;

ForestParameters small_forest(int trees = 10) {
  ForestParameters p;
  p.trees = trees;
  p.threads = 2;
  return p;
}

TEST(ForestTrainer, LearnsAndExactly) {
  auto train = testing::boolean_table(4000, 1, [](bool a, bool b) { return a && b; });
  auto test = testing::boolean_table(2000, 2, [](bool a, bool b) { return a && b; });
  const auto result = ForestTrainer(small_forest()).train(train.x, train.y);
  EXPECT_EQ(accuracy(result.forest.votes(test.x), test.y, 10), 1.0);
}

TEST(ForestTrainer, LearnsXorExactly) {
  // XOR's first split gains nothing on balanced data: the trainer must still split.
  auto rule = [](bool a, bool b) { return a != b; };
  auto train = testing::boolean_table(4000, 3, rule);
  auto test = testing::boolean_table(2000, 4, rule);
  const auto result = ForestTrainer(small_forest()).train(train.x, train.y);
  EXPECT_EQ(accuracy(result.forest.votes(test.x), test.y, 10), 1.0);
}

TEST(ForestTrainer, InformativeFeaturesWinAndOobTracksHeldOut) {
  auto train = testing::informative_table(6000, 3, 12, 5);
  auto test = testing::informative_table(4000, 3, 12, 6);
  ForestParameters p = small_forest(40);
  const auto result =
      ForestTrainer(p).train(train.x, train.y, ImportanceMeasure::OutOfBagPermutation);
  const double held_out = accuracy(result.forest.votes(test.x), test.y, 40);
  EXPECT_GT(held_out, 0.85);
  EXPECT_NEAR(result.oob_accuracy, held_out, 0.03);
  EXPECT_EQ(result.oob_points, train.x.rows);  // with 40 trees every point is out of bag somewhere
  ASSERT_EQ(result.importance.normalized.size(), 15u);
  double lowest_informative = 1e9, highest_noise = -1e9, l1 = 0.0;
  for (std::size_t c = 0; c < 15; ++c) {
    l1 += std::abs(result.importance.normalized[c]);
    if (c < 3)
      lowest_informative = std::min(lowest_informative, result.importance.normalized[c]);
    else
      highest_noise = std::max(highest_noise, result.importance.normalized[c]);
  }
  EXPECT_GT(lowest_informative, highest_noise);
  EXPECT_NEAR(l1, 1.0, 1e-12);  // (2.20) normalises by the L1 norm
  EXPECT_DOUBLE_EQ(result.importance.scaled[result.importance.top(1)[0]], 100.0);
  EXPECT_EQ(result.importance.top(1)[0], 2);  // the heaviest weight in the rule
}

TEST(ForestTrainer, FeaturesATreeNeverTestsScoreZero) {
  auto train = testing::boolean_table(2000, 7, [](bool a, bool) { return a; });
  // A third, constant column: no tree can split on it.
  FeatureMatrix x(train.x.rows, 3);
  std::copy(train.x.values.begin(), train.x.values.end(), x.values.begin());
  const auto result =
      ForestTrainer(small_forest()).train(x, train.y, ImportanceMeasure::OutOfBagPermutation);
  EXPECT_EQ(result.importance.normalized[2], 0.0);
  EXPECT_EQ(result.importance.spread[2], 0.0);
}

TEST(ForestTrainer, SameSeedSameModelBytesOnAnyThreadCount) {
  auto train = testing::informative_table(5000, 4, 6, 8);
  ForestParameters p = small_forest(6);
  std::string bytes[2];
  for (int threads : {1, 2}) {
    p.threads = threads;
    TabularModel model;
    model.column_names = std::vector<std::string>(10, "c");
    const auto result =
        ForestTrainer(p).train(train.x, train.y, ImportanceMeasure::OutOfBagPermutation);
    model.forest = result.forest;
    model.importance = result.importance;
    model.training.parameters = p;
    model.training.parameters.threads = 0;
    bytes[threads - 1] = serialize_model(model);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  p.seed = 99;
  const auto other = ForestTrainer(p).train(train.x, train.y);
  const auto first = ForestTrainer(small_forest(6)).train(train.x, train.y);
  EXPECT_NE(other.forest.node_count() + other.forest.trees()[0].nodes[0].threshold,
            first.forest.node_count() + first.forest.trees()[0].nodes[0].threshold);
}

TEST(ForestTrainer, EdgeCases) {
  // One class only: every tree is one leaf of that class.
  testing::Table one = testing::informative_table(100, 2, 0, 1);
  std::fill(one.y.begin(), one.y.end(), 1);
  const auto single = ForestTrainer(small_forest(3)).train(one.x, one.y);
  for (const auto& t : single.forest.trees()) {
    ASSERT_EQ(t.nodes.size(), 1u);
    EXPECT_EQ(t.nodes[0].leaf_class(), 1);
  }
  // Constant features: nothing to split on.
  FeatureMatrix constant(50, 3);
  Labels mixed(50);
  for (std::size_t i = 0; i < 50; ++i) mixed[i] = i % 2;
  const auto flat = ForestTrainer(small_forest(2)).train(constant, mixed);
  EXPECT_EQ(flat.forest.node_count(), 2u);
  // Fewer points than the minimum split: a leaf.
  testing::Table tiny = testing::informative_table(9, 2, 0, 2);
  tiny.y = {0, 1, 0, 1, 0, 1, 0, 1, 1};
  ForestParameters p = small_forest(1);
  p.sample_fraction = 1.0;
  const auto leaf = ForestTrainer(p).train(tiny.x, tiny.y);
  EXPECT_EQ(leaf.forest.node_count(), 1u);
  EXPECT_EQ(leaf.forest.trees()[0].nodes[0].leaf_class(), 1);
  // The depth limit holds.
  auto deep = testing::informative_table(3000, 5, 5, 3, 0.3);
  p = small_forest(3);
  p.max_depth = 4;
  const auto shallow = ForestTrainer(p).train(deep.x, deep.y);
  for (const auto& t : shallow.forest.trees()) EXPECT_LE(t.depth(), 4);
}

TEST(ForestTrainer, RejectsBadData) {
  testing::Table t = testing::informative_table(20, 2, 0, 1);
  testing::Table nan = t;
  nan.x.column(1)[7] = std::numeric_limits<float>::quiet_NaN();
  try {
    ForestTrainer().train(nan.x, nan.y);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("feature 1 of point 7"), std::string::npos) << e.what();
  }
  testing::Table inf = t;
  inf.x.column(0)[3] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(ForestTrainer().train(inf.x, inf.y), Error);
  testing::Table short_labels = t;
  short_labels.y.pop_back();
  EXPECT_THROW(ForestTrainer().train(short_labels.x, short_labels.y), Error);
  testing::Table bad_label = t;
  bad_label.y[0] = 3;
  EXPECT_THROW(ForestTrainer().train(bad_label.x, bad_label.y), Error);
  ForestParameters p;
  p.trees = 0;
  EXPECT_THROW(ForestTrainer(p).train(t.x, t.y), Error);
  EXPECT_THROW(ForestTrainer().train(FeatureMatrix(), Labels()), Error);
}

TEST(ForestTrainer, InBagDrawsTheFraction) {
  ForestParameters p;
  ForestTrainer trainer(p);
  const auto rows = trainer.in_bag(1000, 3);
  EXPECT_EQ(rows.size(), 600u);
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_EQ(std::adjacent_find(rows.begin(), rows.end()), rows.end());  // no repeats
  EXPECT_NE(rows, trainer.in_bag(1000, 4));
  p.with_replacement = true;
  p.sample_fraction = 1.0;
  const auto bootstrap = ForestTrainer(p).in_bag(1000, 3);
  EXPECT_EQ(bootstrap.size(), 1000u);
  EXPECT_NE(std::adjacent_find(bootstrap.begin(), bootstrap.end()),
            bootstrap.end());  // repeats happen
}

TEST(ForestTrainer, TopFeaturesRetrain) {
  auto train = testing::informative_table(4000, 3, 10, 11);
  const TopFeaturesResult top =
      ForestTrainer(small_forest(20))
          .train_on_top_features(BinnedMatrix::build(train.x), train.y, 3);
  std::vector<std::uint16_t> sorted = top.selected;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::uint16_t>{0, 1, 2}));
  EXPECT_EQ(top.retrained.forest.feature_count(), 3u);
  EXPECT_GT(top.retrained.oob_accuracy, 0.85);
  EXPECT_EQ(top.full_importance.normalized.size(), train.x.cols) << "every column's importance";
}

}  // namespace handseg

namespace handseg {
namespace {

// A value's bin is the number of its column's edges below it, for every value: below, at and
// between the edges, beyond the last, with 1, 16, 17 and 255 edges (the search's block limits).
TEST(Binning, BinCountsTheEdgesBelow) {
  Random random(5);
  for (const std::size_t count :
       {std::size_t{1}, std::size_t{16}, std::size_t{17}, std::size_t{200}, std::size_t{255}}) {
    std::vector<float> edges(count);
    for (std::size_t i = 0; i < count; ++i) edges[i] = static_cast<float>(i) * 2.f - 100.f;
    const BinnedMatrix m(1, {edges});
    for (int k = 0; k < 3000; ++k) {
      const float v = k < 600 ? edges[static_cast<std::size_t>(k) % count]
                              : static_cast<float>(random.uniform(-110.0, 420.0));
      const auto expected =
          static_cast<std::size_t>(std::lower_bound(edges.begin(), edges.end(), v) - edges.begin());
      ASSERT_EQ(m.bin(0, v), expected) << v << " with " << count << " edges";
    }
  }
}

// The radix sort behind the bin edges gives what std::sort + std::unique give.
TEST(Binning, SortedDistinctEqualsSortAndUnique) {
  Random random(11);
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{5000}}) {
    std::vector<float> v(n);
    for (auto& x : v) {
      const double u = random.uniform();
      x = u < 0.1    ? 0.0f
          : u < 0.15 ? -0.0f
          : u < 0.5  ? static_cast<float>(std::floor(random.normal() * 8) / 4)
                     : static_cast<float>(random.normal() * 1e4);
    }
    v.push_back(std::numeric_limits<float>::max());
    v.push_back(-std::numeric_limits<float>::max());
    v.push_back(std::numeric_limits<float>::denorm_min());
    std::vector<float> expected = v;
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    const std::vector<float> got = sorted_distinct(v.data(), v.size());
    ASSERT_EQ(got.size(), expected.size()) << n;
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << i;
  }
}

// Every binning kernel this CPU runs gives each value the count of its column's edges below it
// (so bin > b exactly when v > edges[b]), for columns of 0 to 255 edges and values on, between
// and beyond the edges.
TEST(Binning, EveryKernelCountsTheEdgesBelowEachValue) {
  Random random(5);
  std::vector<std::vector<float>> edges;
  for (const std::size_t n : {0, 1, 15, 16, 17, 100, 254, 255}) {
    std::vector<float> e;
    float at = -50.0f;
    for (std::size_t i = 0; i < n; ++i)
      e.push_back(at += 0.5f + static_cast<float>(random.uniform()));
    edges.push_back(e);
  }
  edges.push_back({-1.0f, -0.0f, 2.0f});  // a zero edge: +0 is not below it
  const std::size_t rows = 4000, cols = edges.size();
  std::vector<float> values(rows * cols);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) {
      const std::vector<float>& e = edges[c];
      const double u = random.uniform();
      float v = static_cast<float>(random.uniform() * 400 - 100);
      if (u < 0.4 && !e.empty()) v = e[random.below(e.size())];  // exactly an edge
      if (u >= 0.4 && u < 0.5) v = 0.0f;
      values[r * cols + c] = v;
    }
  int kernels = 0;
  for (const auto kernel :
       {detail::SimdLevel::None, detail::SimdLevel::Avx2, detail::SimdLevel::Avx512}) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level())) continue;
    ++kernels;
    BinnedMatrix m(rows, edges);
    m.set_rows(
        0, rows, [&](std::size_t r, std::size_t c) { return values[r * cols + c]; }, kernel);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const float v = values[r * cols + c];
        const auto below = std::lower_bound(edges[c].begin(), edges[c].end(), v) - edges[c].begin();
        ASSERT_EQ(int(m.at(r, c)), below)
            << "kernel " << int(kernel) << ", value " << v << ", column " << c;
      }
  }
  EXPECT_GE(kernels, 1);
}

}  // namespace
}  // namespace handseg
