#pragma once
// The tree walk over a tile of 64 neighbouring points, node by node: the points at a node are a
// 64-bit mask, and a split compares its feature's 64 values (contiguous in a column-major tile)
// with its threshold, so a step loads no point's node and gathers nothing. Neighbouring pixels
// mostly take the same path: a tree of ~600 nodes visits about 25 of them per tile of a frame,
// where the lock-step walk (simd_walk.hpp) takes ~10 dependent gathers per point. Chosen at run
// time like simd_walk; the tests compare it with the scalar walk.

#include <cstddef>
#include <cstdint>

#include "forest/simd_walk.hpp"
#include "handseg/forest/early_exit.hpp"

namespace handseg::detail {

/// A tile holds up to 64 points column-major: feature f of point i at tile[(f << kTileWalkShift) +
/// i].
constexpr unsigned kTileWalkShift = 6;
constexpr std::size_t kTileWalkPoints = std::size_t{1} << kTileWalkShift;
/// Trees deeper than this walk by simd_walk instead (the walk keeps a pending node per level).
constexpr int kTileWalkMaxDepth = 63;

/// What a tile walk leaves: the points still walking (with early exit: those not settled), the
/// nodes it visited (the caller's measure of how coherent the tile is), and the points settled
/// inside and outside the mask (their votes may have grown after: trees in flight still add).
struct TileWalkResult {
  std::uint64_t points;
  std::size_t visits;
  std::uint64_t inside;
  std::uint64_t outside;
};

/// The mask of points 0..m-1 (m <= 64).
inline std::uint64_t points_of(std::size_t m) {
  return m >= kTileWalkPoints ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1u;
}

/// Adds the vote of every tree spans[0..trees) to votes[i] for the points i set in `points` of
/// one column-major tile (64 values per feature are read; those of points not set do not
/// matter). With an `exit` rule, a point leaves after a tree once the rule settles its side of
/// [votes > threshold], counting `later_trees` more trees to come after these as left to walk.
/// Leaf classes must be 0 or 1, trees at most kTileWalkMaxDepth deep, and `kernel` not None.
TileWalkResult simd_tile_walk(SimdLevel kernel, const PackedNode* nodes,
                              const std::uint8_t* leaf_class, const TreeSpan* spans,
                              std::size_t trees, std::size_t later_trees, unsigned feature_bits,
                              const float* tile, std::uint64_t points, const EarlyExit* exit,
                              std::uint8_t votes[kTileWalkPoints]);

}  // namespace handseg::detail
