// Training, out-of-bag scoring and permutation importance of the random forest.

#include "handseg/forest/forest_trainer.hpp"

#include "forest/binned_matrix.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/core/random.hpp"

namespace handseg {
namespace {

constexpr std::uint32_t kLabelBit = 0x80000000u;
constexpr std::uint32_t kIndexMask = 0x7FFFFFFFu;

// n log n, tabulated for small n: the split search evaluates it four times per candidate bin.
class XLogX {
 public:
  XLogX() : table_(kSize) {
    for (std::size_t i = 1; i < kSize; ++i)
      table_[i] = static_cast<double>(i) * std::log(static_cast<double>(i));
  }
  double operator()(std::uint32_t n) const {
    return n < kSize ? table_[n] : static_cast<double>(n) * std::log(static_cast<double>(n));
  }

 private:
  static constexpr std::size_t kSize = 1 << 16;
  std::vector<double> table_;
};

const XLogX& xlogx() {
  static const XLogX table;
  return table;
}

struct Split {
  bool found = false;
  std::uint16_t feature = 0;
  std::uint16_t bin = 0;
  double cost = 0.0;  // n_left H(left) + n_right H(right), in nats: minimal is maximal gain (2.17)
};

// Keeps `best` up to date with the split after bin `bin` (left: bins <= bin).
inline void consider(Split& best, std::uint16_t feature, std::size_t bin, std::uint32_t left0,
                     std::uint32_t left1, std::uint32_t total0, std::uint32_t total1) {
  const XLogX& f = xlogx();
  const std::uint32_t left = left0 + left1;
  const std::uint32_t right0 = total0 - left0, right1 = total1 - left1;
  const double cost = f(left) - f(left0) - f(left1) + f(right0 + right1) - f(right0) - f(right1);
  if (!best.found || cost < best.cost) {
    best.found = true;
    best.feature = feature;
    best.bin = static_cast<std::uint16_t>(bin);
    best.cost = cost;
  }
}

// How many points ahead the gathers prefetch.
constexpr std::size_t kPrefetch = 16;

// The best split among the first `candidate_count` of `candidates` for `count` points. Candidate
// thresholds are the upper edges of non-empty bins (the lowest edge of an equal partition).
// Histograms serve every node size, small nodes too: a bin's counts are one increment a point,
// cheaper than sorting the node's (bin, label) keys.
Split best_split(const BinnedMatrix& x, const std::uint32_t* samples, std::size_t count,
                 std::uint32_t total1, const std::vector<std::uint16_t>& candidates,
                 std::size_t candidate_count, std::vector<std::uint32_t>& histograms) {
  Split best;
  const std::uint32_t total0 = static_cast<std::uint32_t>(count) - total1;

  // One pass over the points fills the histograms of every candidate: a point's candidate bins
  // lie in the few cache lines of its row, and no two consecutive increments hit one counter.
  histograms.assign(candidate_count * 512, 0u);
  std::uint32_t* hist = histograms.data();
  const std::uint16_t* features = candidates.data();
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t s = samples[i];
    if (i + kPrefetch < count) {  // the rows of later points, so that their misses overlap
      const std::uint8_t* later = x.row(samples[i + kPrefetch] & kIndexMask);
      for (std::size_t line = 0; line < x.cols(); line += 64) __builtin_prefetch(later + line);
    }
    const std::uint8_t* row = x.row(s & kIndexMask);
    const std::uint32_t label = s >> 31;
    for (std::size_t k = 0; k < candidate_count; ++k)
      ++hist[k * 512 + 2u * row[features[k]] + label];
  }
  for (std::size_t k = 0; k < candidate_count; ++k) {
    const std::uint16_t feature = candidates[k];
    const std::size_t bin_count = x.edges(feature).size() + 1;
    const std::uint32_t* hist = histograms.data() + k * 512;
    std::uint32_t left0 = 0, left1 = 0;
    for (std::size_t b = 0; b + 1 < bin_count; ++b) {
      const std::uint32_t h0 = hist[2 * b], h1 = hist[2 * b + 1];
      if (h0 + h1 == 0) continue;
      left0 += h0;
      left1 += h1;
      if (left0 + left1 == count) break;
      consider(best, feature, b, left0, left1, total0, total1);
    }
  }
  return best;
}

struct PendingNode {
  std::uint32_t begin;
  std::uint32_t end;
  int depth;
  std::int64_t parent;  // node whose right child this is; -1 for the root and left children
};

Tree grow_tree(const BinnedMatrix& x, std::vector<std::uint32_t>& samples,
               const ForestParameters& p, Random& random, std::vector<std::uint32_t>& scratch) {
  const std::size_t d = x.cols();
  const std::size_t mtry = static_cast<std::size_t>(p.mtry(d));
  std::vector<std::uint16_t> features(d);
  for (std::size_t i = 0; i < d; ++i) features[i] = static_cast<std::uint16_t>(i);
  scratch.resize(samples.size());
  std::vector<std::uint32_t> histograms;

  Tree tree;
  std::vector<PendingNode> stack{{0u, static_cast<std::uint32_t>(samples.size()), 0, -1}};
  while (!stack.empty()) {
    const PendingNode work = stack.back();
    stack.pop_back();
    const std::uint32_t index = static_cast<std::uint32_t>(tree.nodes.size());
    tree.nodes.emplace_back();
    if (work.parent >= 0) tree.nodes[static_cast<std::size_t>(work.parent)].right = index;

    const std::uint32_t count = work.end - work.begin;
    std::uint32_t skin = 0;
    for (std::uint32_t i = work.begin; i < work.end; ++i) skin += samples[i] >> 31;
    // Majority class; a tie goes to non-skin (docs/forest.md).
    const std::uint32_t majority = skin * 2 > count ? 1u : 0u;
    auto make_leaf = [&] {
      tree.nodes[index].feature = TreeNode::kLeaf;
      tree.nodes[index].right = majority;
      // The leaf's share of skin points, for soft votes (Forest::probabilities); the thesis's
      // votes read the majority class only.
      tree.nodes[index].threshold = static_cast<float>(skin) / static_cast<float>(count);
    };
    if (work.depth >= p.max_depth || count < p.min_samples_split || skin == 0 || skin == count) {
      make_leaf();
      continue;
    }
    // mtry distinct features by a partial Fisher-Yates shuffle.
    for (std::size_t k = 0; k < mtry; ++k)
      std::swap(features[k], features[k + random.below(d - k)]);
    const Split split =
        best_split(x, samples.data() + work.begin, count, skin, features, mtry, histograms);
    if (!split.found) {  // every drawn feature is constant here
      make_leaf();
      continue;
    }
    // Stable partition: points keep their (ascending) order, which keeps later gathers local.
    std::uint32_t left_end = work.begin;
    std::size_t right_count = 0;
    for (std::uint32_t i = work.begin; i < work.end; ++i) {
      const std::uint32_t s = samples[i];
      if (i + kPrefetch < work.end)
        __builtin_prefetch(x.row(samples[i + kPrefetch] & kIndexMask) + split.feature);
      if (x.at(s & kIndexMask, split.feature) > split.bin)
        scratch[right_count++] = s;
      else
        samples[left_end++] = s;
    }
    std::copy(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(right_count),
              samples.begin() + left_end);

    TreeNode& node = tree.nodes[index];
    node.feature = split.feature;
    node.bin = split.bin;
    node.threshold = x.edges(split.feature)[split.bin];
    stack.push_back({left_end, work.end, work.depth + 1, static_cast<std::int64_t>(index)});
    stack.push_back({work.begin, left_end, work.depth + 1, -1});
  }
  return tree;
}

// The class a tree gives point `row` of binned data, optionally with one feature's bin replaced.
std::uint8_t predict_binned(const Tree& tree, const BinnedMatrix& x, std::uint32_t row,
                            std::uint16_t replaced_feature = TreeNode::kLeaf,
                            std::uint8_t replacement = 0) {
  const TreeNode* nodes = tree.nodes.data();
  const TreeNode* node = nodes;
  while (!node->is_leaf()) {
    const std::uint8_t bin =
        node->feature == replaced_feature ? replacement : x.at(row, node->feature);
    node = bin > node->bin ? nodes + node->right : node + 1;
  }
  return node->leaf_class();
}

// Out-of-bag points: those not in the (sorted) in-bag list.
std::vector<std::uint32_t> out_of_bag(std::size_t points,
                                      const std::vector<std::uint32_t>& in_bag) {
  std::vector<std::uint32_t> oob;
  std::size_t j = 0;
  for (std::uint32_t r = 0; r < points; ++r) {
    while (j < in_bag.size() && in_bag[j] < r) ++j;
    if (j == in_bag.size() || in_bag[j] != r) oob.push_back(r);
  }
  return oob;
}

// w_{m,l} of (2.20) for one tree: correct OOB predictions lost when feature m is shuffled among
// the OOB points. Only points whose path tests m can change, so only those are walked again;
// the result equals re-predicting every point. Features the tree never tests score 0.
std::vector<double> tree_importance(const Tree& tree, const BinnedMatrix& x, const Labels& y,
                                    const std::vector<std::uint32_t>& oob, Random& random) {
  std::vector<double> w(x.cols(), 0.0);
  if (oob.empty()) return w;
  std::vector<std::vector<std::uint32_t>> touched(x.cols());  // positions in `oob` per feature
  std::vector<std::uint8_t> correct(oob.size());
  std::int64_t n_correct = 0;
  std::vector<std::uint16_t> path;
  for (std::uint32_t i = 0; i < oob.size(); ++i) {
    path.clear();
    const TreeNode* node = tree.nodes.data();
    while (!node->is_leaf()) {
      path.push_back(node->feature);
      node = x.at(oob[i], node->feature) > node->bin ? tree.nodes.data() + node->right : node + 1;
    }
    correct[i] = node->leaf_class() == y[oob[i]];
    n_correct += correct[i];
    std::sort(path.begin(), path.end());
    path.erase(std::unique(path.begin(), path.end()), path.end());
    for (auto f : path) touched[f].push_back(i);
  }
  std::vector<std::uint8_t> shuffled(oob.size());
  for (std::size_t m = 0; m < x.cols(); ++m) {
    if (touched[m].empty()) continue;
    for (std::size_t i = 0; i < oob.size(); ++i) shuffled[i] = x.at(oob[i], m);
    for (std::size_t i = shuffled.size(); i > 1; --i)
      std::swap(shuffled[i - 1], shuffled[random.below(i)]);
    std::int64_t change = 0;
    for (std::uint32_t i : touched[m]) {
      const std::uint8_t now =
          predict_binned(tree, x, oob[i], static_cast<std::uint16_t>(m), shuffled[i]) == y[oob[i]];
      change += static_cast<std::int64_t>(now) - correct[i];
    }
    w[m] = static_cast<double>(-change);  // n_correct - n_correct_m
  }
  (void)n_correct;
  return w;
}

}  // namespace

std::vector<std::uint32_t> ForestTrainer::in_bag(std::size_t points, std::size_t tree) const {
  Random random(derive_seed(parameters_.seed, tree));
  const std::size_t wanted =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(parameters_.sample_fraction *
                                                                   static_cast<double>(points))));
  std::vector<std::uint32_t> rows;
  rows.reserve(wanted);
  if (parameters_.with_replacement) {
    for (std::size_t i = 0; i < wanted; ++i)
      rows.push_back(static_cast<std::uint32_t>(random.below(points)));
    std::sort(rows.begin(), rows.end());
  } else {
    std::size_t needed = std::min(wanted, points);
    for (std::size_t r = 0; r < points && needed > 0; ++r)
      if (random.below(points - r) < needed) {  // selection sampling: sorted, no repeats
        rows.push_back(static_cast<std::uint32_t>(r));
        --needed;
      }
  }
  return rows;
}

TrainingResult ForestTrainer::train(const BinnedMatrix& x, const Labels& y,
                                    ImportanceMeasure measure) const {
  const bool importance = measure == ImportanceMeasure::OutOfBagPermutation;
  const auto start = std::chrono::steady_clock::now();
  const ForestParameters& p = parameters_;
  if (x.rows() == 0 || x.cols() == 0)
    detail::fail("training data: there are no points or no features");
  if (y.size() != x.rows())
    detail::fail("training data: ", y.size(), " labels for ", x.rows(), " points");
  if (x.rows() >= (std::size_t{1} << 31)) detail::fail("training data: more than 2^31 points");
  if (x.cols() >= TreeNode::kLeaf)
    detail::fail("training data: at most 65534 features are supported");
  if (p.trees < 1 || p.trees > 255)
    detail::fail("forest: the number of trees must be 1..255, not ", p.trees);
  if (p.max_depth < 0 || p.max_depth > kMaxTreeDepth)
    detail::fail("forest: the maximum depth must be 0..", kMaxTreeDepth,
                 " (the model file's limit), not ", p.max_depth);
  if (!(p.sample_fraction > 0.0) || !(p.sample_fraction <= (p.with_replacement ? 16.0 : 1.0)))
    detail::fail(
        "forest: the sample fraction must be a number in (0, 1] without replacement, (0, 16] with "
        "it; not ",
        p.sample_fraction);
  for (std::size_t r = 0; r < y.size(); ++r)
    if (y[r] > 1)
      detail::fail("training data: label of point ", r, " is ", int(y[r]), " (labels are 0 or 1)");

  TrainingResult result;
  result.points = x.rows();
  for (auto label : y) result.skin_points += label;
  {
    std::ostringstream message;
    message << "training " << p.trees << " trees on " << x.rows() << " points x " << x.cols()
            << " features (" << result.skin_points << " skin), depth " << p.max_depth << ", mtry "
            << p.mtry(x.cols());
    detail::log(log_, LogLevel::Info, message.str());
  }
  if (result.skin_points == 0 || result.skin_points == x.rows())
    detail::log(log_, LogLevel::Warning,
                "training data holds one class only: every tree is a single leaf");

  const int threads = std::min(resolve_threads(p.threads), p.trees);
  std::vector<Tree> trees(static_cast<std::size_t>(p.trees));
  std::vector<std::vector<double>> scores(importance ? trees.size() : 0);
  // OOB vote tallies, merged under a lock: integer sums do not depend on the order of trees.
  std::vector<std::uint8_t> oob_votes(x.rows(), 0), oob_seen(x.rows(), 0);
  std::size_t done = 0;
  std::mutex merge_mutex;
  parallel_for(trees.size(), threads, [&](std::size_t t) {
    Random random(derive_seed(p.seed, t) ^ 0xA5A5A5A5A5A5A5A5ull);
    std::vector<std::uint32_t> rows = in_bag(x.rows(), t);
    const std::vector<std::uint32_t> oob = out_of_bag(x.rows(), rows);
    for (auto& r : rows) r |= y[r] ? kLabelBit : 0u;
    std::vector<std::uint32_t> scratch;
    trees[t] = grow_tree(x, rows, p, random, scratch);
    rows = {};
    scratch = {};
    std::vector<std::uint8_t> predicted(oob.size());
    for (std::size_t i = 0; i < oob.size(); ++i) predicted[i] = predict_binned(trees[t], x, oob[i]);
    if (importance) {
      std::vector<std::uint32_t> scored = oob;
      if (p.importance_max_oob > 0 && scored.size() > p.importance_max_oob) {
        const std::vector<std::size_t> keep =
            subsample_rows(scored.size(), p.importance_max_oob, derive_seed(p.seed, t + 1000003));
        std::vector<std::uint32_t> kept;
        kept.reserve(keep.size());
        for (auto k : keep) kept.push_back(scored[k]);
        scored.swap(kept);
      }
      scores[t] = tree_importance(trees[t], x, y, scored, random);
    }
    std::lock_guard<std::mutex> lock(merge_mutex);
    for (std::size_t i = 0; i < oob.size(); ++i) {
      oob_votes[oob[i]] += predicted[i];
      ++oob_seen[oob[i]];
    }
    ++done;
    if (progress_) progress_(done, trees.size(), "trees");
  });

  std::size_t oob_correct = 0;
  for (std::size_t r = 0; r < x.rows(); ++r) {
    if (oob_seen[r] == 0) continue;
    ++result.oob_points;
    oob_correct += static_cast<std::size_t>((oob_votes[r] * 2 > oob_seen[r] ? 1 : 0) == y[r]);
  }
  result.oob_accuracy =
      result.oob_points ? static_cast<double>(oob_correct) / static_cast<double>(result.oob_points)
                        : 0.0;
  if (importance) result.importance = Importance::from_tree_scores(scores);
  result.forest = Forest(std::move(trees), x.cols());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

BinningParameters binning_for(const ForestParameters& p) {
  BinningParameters binning = p.binning;
  binning.seed = derive_seed(p.seed, 0xB1B1);
  return binning;
}

TrainingResult ForestTrainer::train(const FeatureMatrix& x, const Labels& y,
                                    ImportanceMeasure importance) const {
  validate_training_data(x, y, "training data");
  return train(BinnedMatrix::build(x, binning_for(parameters_), parameters_.threads), y,
               importance);
}

TopFeaturesResult ForestTrainer::train_on_top_features(const BinnedMatrix& x, const Labels& y,
                                                       std::size_t k) const {
  if (k == 0 || k > x.cols()) detail::fail("feature subset: ", k, " features asked of ", x.cols());
  TopFeaturesResult out;
  out.full_importance = train(x, y, ImportanceMeasure::OutOfBagPermutation).importance;
  out.selected = out.full_importance.top(k);
  out.retrained = train(x.select_columns(out.selected), y, ImportanceMeasure::OutOfBagPermutation);
  return out;
}

}  // namespace handseg
