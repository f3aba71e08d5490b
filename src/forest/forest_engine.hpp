#pragma once
// The forest's engine (src/forest/forest.cpp): the trees compiled for inference into packed node
// buffers and walked tile by tile with the SIMD kernels or the scalar lock-step walk. Shared,
// immutable, by every copy of a Forest.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "forest/simd_tile_walk.hpp"
#include "forest/simd_walk.hpp"
#include "handseg/core/error.hpp"
#include "core/huge_page_allocator.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/forest/early_exit.hpp"
#include "handseg/forest/forest.hpp"

namespace handseg::detail {

class ForestEngine {
 public:
  // The Forest API (forest.hpp documents each call).
  ForestEngine(const std::vector<Tree>& trees, std::size_t feature_count)
      : feature_count_(feature_count) {
    compile(trees);
  }

  using WalkKernel = Forest::WalkKernel;
  WalkKernel walk_kernel() const { return static_cast<WalkKernel>(simd_); }
  bool can_walk_with(WalkKernel kernel) const {
    if (kernel == WalkKernel::Scalar) return true;
    return packable_ &&
           static_cast<std::uint8_t>(kernel) <= static_cast<std::uint8_t>(best_simd_level());
  }
  void select_walk(WalkKernel kernel) {
    if (!can_walk_with(kernel))
      fail("forest: this CPU or forest cannot walk with the requested SIMD kernel");
    simd_ = static_cast<SimdLevel>(kernel);
  }

  bool tile_walk() const { return tile_walk_ && simd_ != SimdLevel::None; }
  void select_tile_walk(bool on) {
    if (on && !(tile_walkable_ && simd_ != SimdLevel::None))
      fail("forest: this forest or walk kernel cannot walk tiles node by node");
    tile_walk_ = on && tile_walkable_;
  }

  std::vector<std::uint8_t> votes(const FeatureMatrix& x, int threads = 0) const {
    check_columns(x);
    check_vote_width();
    std::vector<std::uint8_t> out(x.rows, 0);
    parallel_for((x.rows + kTile - 1) / kTile, threads, [&](std::size_t t) {
      const std::size_t first = t * kTile, m = std::min(kTile, x.rows - first);
      walk_all(tile_of_columns(x, first, m), 1, m, out.data() + first, kTileShift);
    });
    return out;
  }

  void votes_of_rows(const float* rows, std::size_t n, std::uint8_t* out, int threads = 0) const {
    check_vote_width();
    std::fill(out, out + n, std::uint8_t{0});
    parallel_for((n + kTile - 1) / kTile, threads, [&](std::size_t t) {
      const std::size_t first = t * kTile, m = std::min(kTile, n - first);
      walk_all(tile_of_rows(rows, first, m), 1, m, out + first, kTileShift);
    });
  }

  std::vector<float> probabilities(const FeatureMatrix& x, int threads = 0) const {
    check_columns(x);
    std::vector<float> out(x.rows, 0.f);
    parallel_for((x.rows + kTile - 1) / kTile, threads, [&](std::size_t t) {
      const std::size_t first = t * kTile, m = std::min(kTile, x.rows - first);
      skin_shares(tile_of_columns(x, first, m), m, out.data() + first);
    });
    return out;
  }

  void probabilities_of_rows(const float* rows, std::size_t n, float* out, int threads = 0) const {
    parallel_for((n + kTile - 1) / kTile, threads, [&](std::size_t t) {
      const std::size_t first = t * kTile, m = std::min(kTile, n - first);
      skin_shares(tile_of_rows(rows, first, m), m, out + first);
    });
  }

  void walk_all(const float* rows, std::size_t stride, std::size_t m, std::uint8_t* votes,
                unsigned feature_shift = 0) const {
    if (is_tile(m, stride, feature_shift)) {
      walk_tile(rows, m, nullptr, votes);
      return;
    }
    std::uint32_t ids[kTile];
    for (std::size_t first = 0; first < m; first += kTile) {
      const std::size_t k = std::min(kTile, m - first);
      for (std::size_t i = 0; i < k; ++i) ids[i] = static_cast<std::uint32_t>(i);
      for (std::size_t t = 0; t < spans_.size(); ++t)
        walk_tree(t, rows + first * stride, stride, feature_shift, ids, k, votes + first);
    }
  }

  void decide(std::size_t n, const EarlyExit& exit, std::uint8_t* skin, std::uint8_t* votes,
              std::uint32_t* active, const float* rows, std::size_t stride,
              unsigned feature_shift = 0) const {
    if (exit.trees() != static_cast<int>(spans_.size()))
      fail("forest: an early-exit rule of ", exit.trees(), " trees for a forest of ",
           spans_.size());
    if (is_tile(n, stride, feature_shift)) {
      walk_tile(rows, n, &exit, skin);
      return;
    }
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      votes[i] = 0;
      if (passable(exit.threshold())) active[m++] = static_cast<std::uint32_t>(i);
    }
    decide_lock_step(0, exit, rows, stride, feature_shift, active, m, votes);
    for (std::size_t i = 0; i < n; ++i) skin[i] = votes[i] > exit.threshold() ? 1 : 0;
  }

 private:
  // Points a tree walks before the next tree: 64 rows of 229 floats fit the L2 cache next to the
  // trees, and give the SIMD walk four registers in flight.
  static constexpr unsigned kTileShift = kTileWalkShift;
  static constexpr std::size_t kTile = std::size_t{1} << kTileShift;
  static constexpr std::size_t kProbeTrees = 2, kCoherentVisits = 120,
                               kSkippedTiles = 7;  // see walk_tile

  bool is_tile(std::size_t m, std::size_t stride, unsigned feature_shift) const {
    return m <= kTile && stride == 1 && feature_shift == kTileShift;
  }
  // Whether any point can pass the threshold: votes > threshold needs more than threshold trees.
  bool passable(int threshold) const {
    return threshold >= 0 && static_cast<std::size_t>(threshold) < spans_.size();
  }

  // This thread's tile of 64 points (reused: no allocation per tile).
  float* scratch_tile() const {
    thread_local std::vector<float> tile;
    tile.resize(kTile * feature_count_);
    return tile.data();
  }

  void check_columns(const FeatureMatrix& x) const {
    if (x.cols != feature_count_)
      fail("the data has ", x.cols, " features but the forest was trained on ", feature_count_);
  }

  // Points first..first+m (m <= 64) of `x` as this thread's column-major tile (feature f of point
  // i at tile[f * 64 + i]): the tile walk reads a feature's values with contiguous loads, the
  // lock-step walk's gathers share lines. (The matrix's columns are copied, not read in place:
  // on unrelated rows the walk would wait on their first reads, which the copy streams.)
  const float* tile_of_columns(const FeatureMatrix& x, std::size_t first, std::size_t m) const {
    float* tile = scratch_tile();
    for (std::size_t c = 0; c < x.cols; ++c) std::copy_n(x.column(c) + first, m, tile + c * kTile);
    return tile;
  }

  // The same tile from row-major points, transposed 16 features at a time: their 16 tile columns
  // stay in the L1 cache while the 64 points' rows are read a cache line each (the plain loop was
  // about a third of the votes).
  const float* tile_of_rows(const float* rows, std::size_t first, std::size_t m) const {
    float* tile = scratch_tile();
    const std::size_t cols = feature_count_;
    constexpr std::size_t block = 16;
    for (std::size_t c0 = 0; c0 < cols; c0 += block) {
      const std::size_t b = std::min(block, cols - c0);
      for (std::size_t i = 0; i < m; ++i) {
        const float* point = rows + (first + i) * cols + c0;
        for (std::size_t c = 0; c < b; ++c) tile[(c0 + c) * kTile + i] = point[c];
      }
    }
    return tile;
  }

  // out[i] = mean over the trees of the skin share of point i's leaf, for a column-major tile of
  // m <= 64 points. Summed in double in tree order, so every kernel and thread count agrees.
  void skin_shares(const float* tile, std::size_t m, float* out) const {
    std::uint32_t ids[kTile], leaves[kTile];
    double sum[kTile] = {};
    for (std::size_t i = 0; i < m; ++i) ids[i] = static_cast<std::uint32_t>(i);
    for (std::size_t t = 0; t < spans_.size(); ++t) {
      leaves_of_tree(t, tile, 1, kTileShift, ids, m, leaves);
      const float* share = skin_share_.data() + spans_[t].first;
      for (std::size_t i = 0; i < m; ++i) sum[i] += share[leaves[i]];
    }
    const double trees = static_cast<double>(std::max<std::size_t>(spans_.size(), 1));
    for (std::size_t i = 0; i < m; ++i) out[i] = static_cast<float>(sum[i] / trees);
  }
  // A column-major tile of m <= 64 points: without an exit rule adds every tree's vote to
  // out[0..m), else out[i] = [votes > threshold] with the rule's early exit, as decide(). The tile
  // walk first, the lock-step walk where it takes over.
  void walk_tile(const float* tile, std::size_t m, const EarlyExit* exit, std::uint8_t* out) const {
    if (m == 0) return;
    alignas(64) std::uint8_t votes[kTile] = {};
    if (!exit) std::copy_n(out, m, votes);
    const std::size_t trees = spans_.size();
    std::uint64_t points = !exit || passable(exit->threshold()) ? points_of(m) : 0;
    std::size_t walked = 0;
    // After a tile that was not coherent, this thread's next kSkippedTiles tiles walk in
    // lock-step without measuring (tables of unrelated rows then pay for 1 probe in 8). Only
    // the speed depends on it, never the votes, nor an exact rule's decisions. A rule at a risk
    // settles a point at other trees in the two walks, so then every tile is measured: its walk,
    // and so its mask, depends on the tile alone, not on what the thread walked before.
    thread_local std::size_t skipped = 0;
    const bool may_skip = !exit || exit->exact();
    if (tile_walk() && points != 0 && skipped > 0 && may_skip) {
      --skipped;
    } else if (tile_walk() && points != 0) {
      // The first trees measure how coherent the tile is: past kCoherentVisits node visits a tree
      // (rows of unrelated points) the rest walk in lock-step, whose overlapping loads pay
      // there; a frame's neighbouring pixels visit few nodes a tree and walk node by node.
      const std::size_t probe = std::min(kProbeTrees, trees);
      TileWalkResult r =
          simd_tile_walk(simd_, packed_nodes_.data(), leaf_class_.data(), spans_.data(), probe,
                         trees - probe, feature_bits_, tile, points, exit, votes);
      std::uint64_t inside = r.inside, outside = r.outside;
      walked = probe;
      if (probe < trees && r.visits <= probe * kCoherentVisits) {
        r = simd_tile_walk(simd_, packed_nodes_.data(), leaf_class_.data(), spans_.data() + probe,
                           trees - probe, 0, feature_bits_, tile, r.points, exit, votes);
        inside |= r.inside;
        outside |= r.outside;
        walked = trees;
      } else {
        skipped = kSkippedTiles;
      }
      points = r.points;
      // A point settled at a risk may have its votes on the other side: its side is the rule's.
      if (exit) settle(votes, m, inside, outside, exit->threshold());
    }
    if (walked < trees && points != 0) {
      std::uint32_t ids[kTile];
      std::size_t n = 0;
      for (std::size_t i = 0; i < m; ++i)
        if (points >> i & 1u) ids[n++] = static_cast<std::uint32_t>(i);
      if (!exit)
        for (std::size_t t = walked; t < trees; ++t)
          walk_tree(t, tile, 1, kTileShift, ids, n, votes);
      else
        decide_lock_step(walked, *exit, tile, 1, kTileShift, ids, n, votes);
    }
    if (!exit)
      std::copy_n(votes, m, out);
    else
      for (std::size_t i = 0; i < m; ++i) out[i] = votes[i] > exit->threshold() ? 1 : 0;
  }

  // Puts the votes of the points settled inside (outside) the mask on that side of the threshold.
  static void settle(std::uint8_t* votes, std::size_t m, std::uint64_t inside,
                     std::uint64_t outside, int threshold) {
    const auto above = static_cast<std::uint8_t>(threshold + 1);
    for (std::size_t i = 0; i < m; ++i) {
      if (inside >> i & 1u) votes[i] = std::max(votes[i], above);
      if (outside >> i & 1u) votes[i] = std::min(votes[i], static_cast<std::uint8_t>(threshold));
    }
  }

  // The early-exit walk from tree `first_tree` on for the points active[0..m) (their votes so far
  // in votes[]), a tree at a time in lock-step; a point settled inside gets votes above the
  // threshold.
  void decide_lock_step(std::size_t first_tree, const EarlyExit& exit, const float* rows,
                        std::size_t stride, unsigned shift, std::uint32_t* active, std::size_t m,
                        std::uint8_t* votes) const {
    const int trees = static_cast<int>(spans_.size());
    const int threshold = exit.threshold();
    for (int t = static_cast<int>(first_tree); t < trees && m > 0; ++t) {
      walk_tree(static_cast<std::size_t>(t), rows, stride, shift, active, m, votes);
      const int left = trees - t - 1;
      const int no = exit.no_at(left), yes = exit.yes_at(left);
      std::size_t kept = 0;
      for (std::size_t j = 0; j < m; ++j) {
        std::uint8_t& v = votes[active[j]];
        if (v >= yes)
          v = std::max(v, static_cast<std::uint8_t>(threshold + 1));
        else if (v > no)
          active[kept++] = active[j];
      }
      m = kept;
    }
  }

  void check_vote_width() const {
    if (spans_.size() > 255) fail("votes of more than 255 trees do not fit 8 bits");
  }

  /// Adds tree t's vote for points ids[0..m) (feature f at rows[id * stride + (f << shift)]) to
  /// votes[id].
  void walk_tree(std::size_t t, const float* rows, std::size_t stride, unsigned shift,
                 const std::uint32_t* ids, std::size_t m, std::uint8_t* votes) const {
    if (!packable_ || simd_ == SimdLevel::None) {
      with_scalar_nodes(t, [&](const auto& nodes) {
        walk_scalar(nodes, spans_[t].depth, rows, stride, shift, ids, m,
                    [&nodes, votes](std::uint32_t id, std::uint32_t leaf) {
                      votes[id] += nodes.leaf_class(leaf);
                    });
      });
    } else {
      const TreeSpan& span = spans_[t];
      simd_walk(simd_, packed_nodes_.data() + span.first, leaf_class_.data() + span.first,
                &top_levels_[t], span.depth, feature_bits_, rows, stride, shift, ids, m, votes);
    }
  }

  /// Writes the leaf of tree t (its index in the tree) that point ids[i] reaches to leaves[ids[i]].
  void leaves_of_tree(std::size_t t, const float* rows, std::size_t stride, unsigned shift,
                      const std::uint32_t* ids, std::size_t m, std::uint32_t* leaves) const {
    if (!packable_ || simd_ == SimdLevel::None) {
      with_scalar_nodes(t, [&](const auto& nodes) {
        walk_scalar(nodes, spans_[t].depth, rows, stride, shift, ids, m,
                    [leaves](std::uint32_t id, std::uint32_t leaf) { leaves[id] = leaf; });
      });
    } else {
      const TreeSpan& span = spans_[t];
      simd_walk_to_leaves(simd_, packed_nodes_.data() + span.first, &top_levels_[t], span.depth,
                          feature_bits_, rows, stride, shift, ids, m, leaves);
    }
  }

  // f(nodes) with tree t's nodes as the scalar walk reads them: 12-byte ones where the forest is
  // not packable, else the packed ones.
  template <class F>
  void with_scalar_nodes(std::size_t t, F&& f) const {
    const std::size_t first = spans_[t].first;
    if (!packable_)
      f(WideNodes{wide_nodes_.data() + first});
    else
      f(PackedNodes{packed_nodes_.data() + first, leaf_class_.data() + first, feature_bits_});
  }

  // Groups of 8 points walk the tree in lock-step, leaves looping on themselves, so the walk has
  // no data-dependent branch and the node loads of a group overlap; a group stops once none of
  // its points moved (all at leaves), at most the tree's depth. (A lane is not refilled with the
  // next point when it reaches a leaf: the leaf test would be a branch.)
  // at_leaf(id, leaf) takes each point's leaf (walk_tree adds its class to the point's votes).
  template <class Nodes, class AtLeaf>
  static void walk_scalar(const Nodes& nodes, int depth, const float* rows, std::size_t stride,
                          unsigned shift, const std::uint32_t* ids, std::size_t m,
                          const AtLeaf& at_leaf) {
    constexpr std::size_t group = 8;
    for (std::size_t first = 0; first < m; first += group) {
      const std::size_t k = std::min(group, m - first);
      std::uint32_t at[group] = {};
      const float* point[group];
      for (std::size_t j = 0; j < k; ++j) point[j] = rows + ids[first + j] * stride;
      for (int step = 0; step < depth; ++step) {
        std::uint32_t moved = 0;
        for (std::size_t j = 0; j < k; ++j) {
          // A select by arithmetic: compilers turn the ?: into a branch, which mispredicts half the
          // time.
          const std::uint32_t go =
              0u - static_cast<std::uint32_t>(point[j][std::size_t{nodes.feature(at[j])} << shift] >
                                              nodes.threshold(at[j]));
          const std::uint32_t next = (at[j] + 1) ^ (go & ((at[j] + 1) ^ nodes.right(at[j])));
          moved |= next ^ at[j];
          at[j] = next;
        }
        if (moved == 0) break;
      }
      for (std::size_t j = 0; j < k; ++j) at_leaf(ids[first + j], at[j]);
    }
  }

  /// A node for the walk: a leaf tests feature 0 against -inf and goes to itself. Forests whose
  /// feature and right child do not fit the 32 bits of a packed node, or on a CPU without a SIMD
  /// walk, keep these.
  struct WideNode {
    float threshold;
    std::uint32_t right;
    std::uint16_t feature;
    std::uint16_t leaf_class;
  };
  static_assert(sizeof(WideNode) == 12, "WideNode is packed to 12 bytes");
  struct WideNodes {
    const WideNode* nodes;
    float threshold(std::uint32_t i) const { return nodes[i].threshold; }
    std::uint32_t feature(std::uint32_t i) const { return nodes[i].feature; }
    std::uint32_t right(std::uint32_t i) const { return nodes[i].right; }
    std::uint8_t leaf_class(std::uint32_t i) const {
      return static_cast<std::uint8_t>(nodes[i].leaf_class);
    }
  };
  struct PackedNodes {
    const PackedNode* nodes;
    const std::uint8_t* leaf;
    unsigned bits;
    float threshold(std::uint32_t i) const { return nodes[i].threshold; }
    std::uint32_t feature(std::uint32_t i) const { return nodes[i].packed & ((1u << bits) - 1u); }
    std::uint32_t right(std::uint32_t i) const { return nodes[i].packed >> bits; }
    std::uint8_t leaf_class(std::uint32_t i) const { return leaf[i]; }
  };

  // The trees for inference, all in one buffer: packed (8 bytes a node, for the SIMD walk and,
  // when chosen, the scalar one) when the CPU has a SIMD walk and every tree's feature and right
  // child fit 32 bits, else wide (12 bytes).
  void compile(const std::vector<Tree>& trees) {
    feature_bits_ = 1;
    while ((std::size_t{1} << feature_bits_) < feature_count_) ++feature_bits_;
    packable_ = feature_bits_ < 32;
    spans_.clear();
    std::size_t total = 0;
    for (const auto& tree : trees) {
      spans_.push_back({total, tree.depth()});
      total += tree.nodes.size();
      packable_ = packable_ && (tree.nodes.size() >> (32 - feature_bits_)) == 0;
    }
    simd_ = packable_ ? best_simd_level() : SimdLevel::None;
    // Without a SIMD walk, the scalar walk reads 12-byte nodes: decoding packed ones cost it
    // about a sixth of its time.
    packable_ = packable_ && simd_ != SimdLevel::None;
    tile_walkable_ = packable_;
    for (std::size_t t = 0; t < trees.size(); ++t) {
      tile_walkable_ = tile_walkable_ && spans_[t].depth <= kTileWalkMaxDepth;
      for (const TreeNode& n : trees[t].nodes)
        tile_walkable_ = tile_walkable_ && (!n.is_leaf() || n.leaf_class() <= 1);
    }
    tile_walk_ = tile_walkable_;
    skin_share_.assign(total, 0.f);
    if (packable_)
      for (const auto& tree : trees) top_levels_.push_back(top_levels(tree));
    if (packable_) {
      packed_nodes_.resize(total);
      leaf_class_.resize(total);
    } else {
      wide_nodes_.resize(total);
    }
    for (std::size_t t = 0; t < trees.size(); ++t) {
      const std::size_t first = spans_[t].first;
      const std::vector<TreeNode>& nodes = trees[t].nodes;
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const TreeNode& n = nodes[i];
        const bool leaf = n.is_leaf();
        const float threshold = leaf ? -std::numeric_limits<float>::infinity() : n.threshold;
        const auto right = static_cast<std::uint32_t>(leaf ? i : n.right);
        const std::uint16_t feature = leaf ? 0 : n.feature;
        const std::uint8_t leaf_class = leaf ? n.leaf_class() : 0;
        if (leaf) skin_share_[first + i] = n.skin_share();
        if (packable_) {
          packed_nodes_[first + i] = {threshold, (right << feature_bits_) | feature};
          leaf_class_[first + i] = leaf_class;
        } else {
          wide_nodes_[first + i] = {threshold, right, feature, leaf_class};
        }
      }
    }
  }

  // A tree's first levels for the SIMD walks (TopLevels).
  static TopLevels top_levels(const Tree& tree) {
    TopLevels top{};
    std::uint32_t node_of[2 * TopLevels::kFirstExit + 1] = {};  // heap slot -> node
    for (int s = 0; s < TopLevels::kFirstExit; ++s) {
      const TreeNode& n = tree.nodes[node_of[s]];
      const bool leaf = n.is_leaf();
      top.threshold[s] = leaf ? -std::numeric_limits<float>::infinity() : n.threshold;
      top.feature[s] = leaf ? 0 : n.feature;
      node_of[2 * s + 1] = leaf ? node_of[s] : node_of[s] + 1;
      node_of[2 * s + 2] = leaf ? node_of[s] : n.right;
    }
    for (int s = 0; s < 16; ++s) top.exit[s] = node_of[TopLevels::kFirstExit + s];
    for (int s = 0; s < 8; ++s) top.exit8[s] = node_of[TopLevels::kFirstExit8 + s];
    return top;
  }

  std::vector<TreeSpan> spans_;
  std::vector<TopLevels> top_levels_;
  std::vector<PackedNode, HugePageAllocator<PackedNode>> packed_nodes_;
  std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>> leaf_class_;
  std::vector<WideNode, HugePageAllocator<WideNode>> wide_nodes_;
  std::vector<float> skin_share_;  // per node, in the buffers' order: a leaf's TreeNode::skin_share
  unsigned feature_bits_ = 1;
  bool packable_ = false;
  bool tile_walkable_ = false;  // whether simd_tile_walk can walk these trees
  bool tile_walk_ = false;      // and whether column-major tiles of 64 walk by it
  SimdLevel simd_ = SimdLevel::None;
  std::size_t feature_count_ = 0;
};

}  // namespace handseg::detail
