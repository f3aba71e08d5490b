#pragma once
// A trained forest: votes 0..T per point (4.2), from a feature matrix or any value source.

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

  /// Adds each tree's vote for points 0..n-1 to votes[i]; value(i, feature) reads a point's
  /// feature. Groups of points walk a tree in lock-step for exactly the tree's depth, leaves
  /// looping on themselves, so the walk has no data-dependent branch and the node loads of a
  /// group overlap. Values must not be NaN.
  template <class Value>
  void walk_lockstep(std::size_t n, std::uint8_t* votes, Value&& value) const {
    constexpr std::size_t group = 8;
    for (const auto& tree : compiled_) {
      const InferenceNode* nodes = tree.nodes.data();
      for (std::size_t first = 0; first < n; first += group) {
        const std::size_t m = std::min(group, n - first);
        std::uint32_t at[group] = {};
        for (int step = 0; step < tree.depth; ++step)
          for (std::size_t j = 0; j < m; ++j) {
            const InferenceNode& node = nodes[at[j]];
            at[j] = value(first + j, node.feature) > node.threshold ? node.greater : at[j] + 1;
          }
        for (std::size_t j = 0; j < m; ++j) votes[first + j] += static_cast<std::uint8_t>(nodes[at[j]].leaf_class);
      }
    }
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
