#pragma once
// The tree walk over points with SIMD gathers: 16 points per AVX-512 register (or 8 per
// AVX2 one) walk a tree in lock-step, several registers interleaved so that one's gathers
// overlap another's. Chosen at run time from what the CPU has; the scalar walk in forest.hpp is
// the fallback and the reference (the tests compare them on every kernel this CPU runs).

#include <cstddef>
#include <cstdint>

namespace handseg::detail {

/// A node packed for the gathers: a split's feature in the low `feature_bits` of `packed` and its
/// right child's index above; a leaf tests feature 0 against -inf and names itself, so it stays.
struct PackedNode {
  float threshold;
  std::uint32_t packed;
};
static_assert(sizeof(PackedNode) == 8, "PackedNode is packed to 8 bytes");

enum class SimdWalk : std::uint8_t { None, Avx2, Avx512 };

/// The widest kernel this CPU runs (None off x86-64 or without AVX2).
SimdWalk best_simd_walk();

/// For i < m: walks point ids[i] (its feature f at rows[ids[i] * stride + (f << feature_shift)])
/// from the root of `nodes` to a leaf in at most `depth` steps and adds that leaf's class
/// (leaf_class[node]) to votes[ids[i]]. `kernel` must not be None and must run on this CPU; every
/// index into `rows` < 2^31.
void simd_walk(SimdWalk kernel, const PackedNode* nodes, const std::uint8_t* leaf_class, int depth,
               unsigned feature_bits, const float* rows, std::size_t stride, unsigned feature_shift,
               const std::uint32_t* ids, std::size_t m, std::uint8_t* votes);

}  // namespace handseg::detail
