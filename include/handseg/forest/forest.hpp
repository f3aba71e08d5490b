#pragma once
// A trained forest: votes 0..T per point (4.2), from a feature matrix or any value source.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/tree.hpp"

namespace handseg {

class Forest {
 public:
  Forest() = default;
  Forest(std::vector<Tree> trees, std::size_t feature_count)
      : trees_(std::move(trees)), feature_count_(feature_count) {
    compile();
  }

  const std::vector<Tree>& trees() const { return trees_; }
  std::size_t tree_count() const { return trees_.size(); }
  /// Features a point has (trees index into 0..feature_count-1).
  std::size_t feature_count() const { return feature_count_; }

  std::size_t node_count() const {
    std::size_t n = 0;
    for (const auto& t : trees_) n += t.nodes.size();
    return n;
  }

  /// Votes of every row of `x`. Thread-safe; `threads` <= 0 uses every core.
  std::vector<std::uint8_t> votes(const FeatureMatrix& x, int threads = 0) const {
    if (x.cols != feature_count_)
      detail::fail("the data has ", x.cols, " features but the forest was trained on ", feature_count_);
    if (trees_.size() > 255) detail::fail("votes of more than 255 trees do not fit 8 bits");
    std::vector<std::uint8_t> out(x.rows, 0);
    // Tiles of rows copied row-major (a node's feature is then one cache line away from the
    // last), each tree walked over the whole tile before the next (its hot nodes stay cached).
    constexpr std::size_t tile = 64;
    parallel_for((x.rows + tile - 1) / tile, threads, [&](std::size_t t) {
      const std::size_t begin = t * tile, end = std::min(x.rows, begin + tile), n = end - begin;
      std::vector<float> rows(n * x.cols);
      for (std::size_t c = 0; c < x.cols; ++c) {
        const float* column = x.column(c) + begin;
        for (std::size_t r = 0; r < n; ++r) rows[r * x.cols + c] = column[r];
      }
      std::uint8_t* votes_out = out.data() + begin;
      walk_lockstep(n, votes_out, [&](std::size_t r, std::uint16_t f) { return rows[r * x.cols + f]; });
    });
    return out;
  }

  /// Votes of n points stored row-major (point i's features at rows[i * feature_count()]),
  /// written to out[0..n), without copying them. Values must be finite.
  void votes_of_rows(const float* rows, std::size_t n, std::uint8_t* out, int threads = 0) const {
    if (trees_.size() > 255) detail::fail("votes of more than 255 trees do not fit 8 bits");
    const std::size_t cols = feature_count_;
    // Every tree walks a tile before the next, so its hot nodes stay cached; 32 rows of 229 floats
    // fit the L1 cache (64 and 256 were measured slower).
    constexpr std::size_t tile = 32;
    parallel_for((n + tile - 1) / tile, threads, [&](std::size_t t) {
      const std::size_t first = t * tile, m = std::min(tile, n - first);
      std::fill(out + first, out + first + m, std::uint8_t{0});
      walk_tree_all(first, m, out, [&](std::size_t r, std::uint16_t f) { return rows[r * cols + f]; });
    });
  }

  /// Adds each tree's vote for points 0..n-1 to votes[i]; value(i, feature) reads a point's
  /// feature. Values must not be NaN.
  template <class Value>
  void walk_lockstep(std::size_t n, std::uint8_t* votes, Value&& value) const {
    for (std::size_t t = 0; t < compiled_.size(); ++t)
      walk_tree(t, n, [](std::size_t i) { return i; }, votes, value);
  }

  /// Adds every tree's vote for points first..first+m-1 to votes[i], tree by tree.
  template <class Value>
  void walk_tree_all(std::size_t first, std::size_t m, std::uint8_t* votes, Value&& value) const {
    for (std::size_t t = 0; t < compiled_.size(); ++t)
      walk_tree(t, m, [first](std::size_t i) { return first + i; }, votes, value);
  }

  /// Adds tree t's vote for the points point(0..m-1) to votes[point(i)]. Groups of 8 points walk
  /// the tree in lock-step, leaves looping on themselves, so the walk has no data-dependent
  /// branch and the node loads of a group overlap; a group stops once none of its points moved
  /// (all at leaves), at most the tree's depth. (Refilling a lane with the next point as soon as
  /// it reaches a leaf was measured slower: the leaf test is a branch.)
  template <class Point, class Value>
  void walk_tree(std::size_t t, std::size_t m, Point&& point, std::uint8_t* votes, Value&& value) const {
    constexpr std::size_t group = 8;
    const InferenceNode* nodes = compiled_[t].nodes.data();
    const int depth = compiled_[t].depth;
    for (std::size_t first = 0; first < m; first += group) {
      const std::size_t k = std::min(group, m - first);
      std::uint32_t at[group] = {};
      std::size_t id[group];
      for (std::size_t j = 0; j < k; ++j) id[j] = point(first + j);
      for (int step = 0; step < depth; ++step) {
        std::uint32_t moved = 0;
        for (std::size_t j = 0; j < k; ++j) {
          const InferenceNode& node = nodes[at[j]];
          // A select by arithmetic: compilers turn the ?: into a branch, which mispredicts half the time.
          const std::uint32_t go = 0u - static_cast<std::uint32_t>(value(id[j], node.feature) > node.threshold);
          const std::uint32_t next = (at[j] + 1) ^ (go & ((at[j] + 1) ^ node.greater));
          moved |= next ^ at[j];
          at[j] = next;
        }
        if (moved == 0) break;
      }
      for (std::size_t j = 0; j < k; ++j) votes[id[j]] += static_cast<std::uint8_t>(nodes[at[j]].leaf_class);
    }
  }

  /// skin[i] = [votes of point i > threshold] with exact early exit: after each tree, a point
  /// leaves the walk once its side is settled (votes > threshold already, or too few trees left
  /// to pass it). Identical to thresholding the full votes. `votes` and `active` are scratch of
  /// n entries (reused by the caller from call to call).
  template <class Value>
  void decide(std::size_t n, int threshold, std::uint8_t* skin, std::uint8_t* votes, std::uint32_t* active,
              Value&& value) const {
    const int trees = static_cast<int>(compiled_.size());
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      votes[i] = 0;
      if (trees > threshold && threshold >= 0) active[m++] = static_cast<std::uint32_t>(i);
    }
    for (int t = 0; t < trees && m > 0; ++t) {
      walk_tree(static_cast<std::size_t>(t), m, [&](std::size_t j) { return active[j]; }, votes, value);
      const int remaining = trees - t - 1;
      std::size_t kept = 0;
      for (std::size_t j = 0; j < m; ++j) {
        const int v = votes[active[j]];
        if (v <= threshold && v + remaining > threshold) active[kept++] = active[j];
      }
      m = kept;
    }
    for (std::size_t i = 0; i < n; ++i) skin[i] = votes[i] > threshold ? 1 : 0;
  }

 private:
  /// A node for the branch-free walk: a leaf tests feature 0 against -inf and goes to itself.
  struct InferenceNode {
    float threshold;
    std::uint32_t greater;
    std::uint16_t feature;
    std::uint16_t leaf_class;
  };
  static_assert(sizeof(InferenceNode) == 12, "InferenceNode is packed to 12 bytes");
  struct InferenceTree {
    std::vector<InferenceNode> nodes;
    int depth = 0;
  };

  void compile() {
    compiled_.clear();
    for (const auto& tree : trees_) {
      InferenceTree t;
      t.depth = tree.depth();
      t.nodes.resize(tree.nodes.size());
      for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
        const TreeNode& n = tree.nodes[i];
        if (n.is_leaf())
          t.nodes[i] = {-std::numeric_limits<float>::infinity(), static_cast<std::uint32_t>(i), 0, n.leaf_class()};
        else
          t.nodes[i] = {n.threshold, n.right, n.feature, 0};
      }
      compiled_.push_back(std::move(t));
    }
  }

  std::vector<Tree> trees_;
  std::vector<InferenceTree> compiled_;
  std::size_t feature_count_ = 0;
};

}  // namespace handseg
