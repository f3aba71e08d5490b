#pragma once
// The tree walk over points with SIMD gathers: 16 points per AVX-512 register (or 8 per
// AVX2 one) walk a tree in lock-step, several registers interleaved so that one's gathers
// overlap another's. Chosen at run time from what the CPU has; the scalar walk in forest.hpp is
// the fallback and the reference (the tests compare them on every kernel this CPU runs).

#include <cstddef>
#include <cstdint>

#include "core/simd_level.hpp"

namespace handseg::detail {

/// A node packed for the gathers: a split's feature in the low `feature_bits` of `packed` and its
/// right child's index above; a leaf tests feature 0 against -inf and names itself, so it stays.
struct PackedNode {
  float threshold;
  std::uint32_t packed;
};
static_assert(sizeof(PackedNode) == 8, "PackedNode is packed to 8 bytes");

/// A tree's first levels in heap order (slot s has children 2s + 1 and 2s + 2), which the SIMD
/// walks read from registers: thresholds and features of slots 0..14 (a leaf: -inf and feature
/// 0, so it goes right to itself), and the node each slot after the AVX-512 walk's four levels
/// (15..30) and the AVX2 walk's three (7..14) stands for.
struct TopLevels {
  static constexpr int kLevels = 4, kFirstExit = 15;   // 16 lanes
  static constexpr int kLevels8 = 3, kFirstExit8 = 7;  // 8 lanes
  float threshold[16];
  std::uint32_t feature[16];
  std::uint32_t exit[16];
  std::uint32_t exit8[8];
};

/// For i < m: walks point ids[i] (its feature f at rows[ids[i] * stride + (f << feature_shift)])
/// from the root of `nodes` to a leaf in at most `depth` steps and adds that leaf's class
/// (leaf_class[node]) to votes[ids[i]]. `top` (may be null) is the tree's first levels. `kernel`
/// must not be None and must run on this CPU; every index into `rows` < 2^31.
void simd_walk(SimdLevel kernel, const PackedNode* nodes, const std::uint8_t* leaf_class,
               const TopLevels* top, int depth, unsigned feature_bits, const float* rows,
               std::size_t stride, unsigned feature_shift, const std::uint32_t* ids, std::size_t m,
               std::uint8_t* votes);

/// The same walk, writing the leaf each point reaches (its index in `nodes`) to leaves[ids[i]]
/// instead of adding votes (Forest::probabilities reads the leaves' skin shares).
void simd_walk_to_leaves(SimdLevel kernel, const PackedNode* nodes, const TopLevels* top, int depth,
                         unsigned feature_bits, const float* rows, std::size_t stride,
                         unsigned feature_shift, const std::uint32_t* ids, std::size_t m,
                         std::uint32_t* leaves);

/// Where a tree's nodes start in a forest's node buffer (child indices count from there), and its
/// depth.
struct TreeSpan {
  std::size_t first = 0;
  int depth = 0;
};

}  // namespace handseg::detail
