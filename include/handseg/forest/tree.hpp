#pragma once
// A decision tree for inference: a flat array of 12-byte nodes in depth-first order, so a
// node's left child is the next node and only the right child's index is stored.

#include <cstdint>
#include <vector>

namespace handseg {

/// The deepest a tree may grow (the root is depth 0): the model file's limit.
constexpr int kMaxTreeDepth = 64;

struct TreeNode {
  static constexpr std::uint16_t kLeaf = 0xFFFF;
  float threshold = 0.f;    // split (2.13): right child when value > threshold; for a leaf,
                            // the share of its training points that are skin (0..1)
  std::uint32_t right = 0;  // right child's index; for a leaf, its class (0 or 1)
  std::uint16_t feature = kLeaf;
  std::uint16_t bin = 0;  // training bin of the threshold (for permutation importance)

  bool is_leaf() const { return feature == kLeaf; }
  std::uint8_t leaf_class() const { return static_cast<std::uint8_t>(right); }
  float skin_share() const { return threshold; }
};
static_assert(sizeof(TreeNode) == 12, "TreeNode is packed to 12 bytes");

struct Tree {
  std::vector<TreeNode> nodes;

  /// Depth of the deepest leaf (the root alone is depth 0).
  int depth() const {
    int deepest = 0;
    std::vector<std::pair<std::uint32_t, int>> stack{{0u, 0}};
    while (!stack.empty()) {
      auto [i, d] = stack.back();
      stack.pop_back();
      if (nodes[i].is_leaf()) {
        deepest = std::max(deepest, d);
      } else {
        stack.push_back({i + 1, d + 1});
        stack.push_back({nodes[i].right, d + 1});
      }
    }
    return deepest;
  }
};

}  // namespace handseg
