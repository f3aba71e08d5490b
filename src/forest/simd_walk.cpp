#include "forest/simd_walk.hpp"

#include <algorithm>

#include "core/x86_intrinsics.hpp"

namespace handseg::detail {

#ifdef HANDSEG_X86_SIMD
namespace {

// G registers of 16 points each walk together (their gathers overlap); a register stops
// counting once none of its points moved, the group once none of its registers did.
template <int G>
__attribute__((target("avx512f"))) void walk_avx512(
    const PackedNode* nodes, const std::uint8_t* leaf_class, const TopLevels* top, int depth,
    unsigned feature_bits, const float* rows, std::size_t stride, unsigned feature_shift,
    const std::uint32_t* ids, std::size_t m, std::uint8_t* votes, std::uint32_t* leaves) {
  constexpr std::size_t lanes = 16;
  const __m512i one = _mm512_set1_epi32(1),
                feature_mask = _mm512_set1_epi32(static_cast<int>((1u << feature_bits) - 1u));
  const __m512i stride_v = _mm512_set1_epi32(static_cast<int>(stride));
  const __m512i shift = _mm512_set1_epi32(static_cast<int>(feature_bits));
  const __m128i feature_step = _mm_cvtsi32_si128(static_cast<int>(feature_shift));
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_add_epi32(even, one);
  for (std::size_t first = 0; first < m; first += G * lanes) {
    __m512i at[G], base[G];
    __mmask16 live[G];
    for (int g = 0; g < G; ++g) {
      const std::size_t begin = first + g * lanes;
      const std::size_t k = begin < m ? std::min(lanes, m - begin) : 0;
      live[g] = static_cast<__mmask16>((1u << k) - 1u);
      base[g] =
          _mm512_mullo_epi32(_mm512_maskz_loadu_epi32(live[g], ids + std::min(begin, m)), stride_v);
      at[g] = _mm512_setzero_si512();
    }
    int steps = depth;
    if (top) {
      // The first levels from registers: a node's threshold and feature by a permute of the
      // 16-entry table at the lane's heap slot, so a step gathers only the feature value.
      const __m512 thresholds = _mm512_loadu_ps(top->threshold);
      const __m512i features = _mm512_loadu_si512(top->feature);
      __m512i slot[G];
      for (int g = 0; g < G; ++g) slot[g] = _mm512_setzero_si512();
      for (int step = 0; step < TopLevels::kLevels; ++step)
        for (int g = 0; g < G; ++g) {
          const __m512 threshold = _mm512_permutexvar_ps(slot[g], thresholds);
          const __m512i column = _mm512_add_epi32(
              base[g], _mm512_sll_epi32(_mm512_permutexvar_epi32(slot[g], features), feature_step));
          const __m512 value =
              _mm512_mask_i32gather_ps(_mm512_setzero_ps(), live[g], column, rows, 4);
          const __mmask16 right = _mm512_mask_cmp_ps_mask(live[g], value, threshold, _CMP_GT_OQ);
          const __m512i left_slot = _mm512_add_epi32(_mm512_slli_epi32(slot[g], 1), one);
          slot[g] = _mm512_mask_add_epi32(left_slot, right, left_slot, one);
        }
      const __m512i exits = _mm512_loadu_si512(top->exit);
      const __m512i first_exit = _mm512_set1_epi32(TopLevels::kFirstExit);
      for (int g = 0; g < G; ++g)
        at[g] = _mm512_permutexvar_epi32(_mm512_sub_epi32(slot[g], first_exit), exits);
      steps = std::max(0, depth - TopLevels::kLevels);
    }
    for (int step = 0; step < steps; ++step) {
      __mmask16 moved = 0;
      for (int g = 0; g < G; ++g) {
        // A node is one 64-bit gather (8 points per gather), split into thresholds and words.
        const __m512i low =
            _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), static_cast<__mmask8>(live[g]),
                                        _mm512_castsi512_si256(at[g]), nodes, 8);
        const __m512i high =
            _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), static_cast<__mmask8>(live[g] >> 8),
                                        _mm512_extracti64x4_epi64(at[g], 1), nodes, 8);
        const __m512 threshold = _mm512_castsi512_ps(_mm512_permutex2var_epi32(low, even, high));
        const __m512i word = _mm512_permutex2var_epi32(low, odd, high);
        const __m512i column = _mm512_add_epi32(
            base[g], _mm512_sll_epi32(_mm512_and_si512(word, feature_mask), feature_step));
        const __m512 value =
            _mm512_mask_i32gather_ps(_mm512_setzero_ps(), live[g], column, rows, 4);
        const __mmask16 right = _mm512_mask_cmp_ps_mask(live[g], value, threshold, _CMP_GT_OQ);
        const __m512i next = _mm512_mask_blend_epi32(right, _mm512_add_epi32(at[g], one),
                                                     _mm512_srlv_epi32(word, shift));
        const __mmask16 changed = _mm512_mask_cmpneq_epi32_mask(live[g], next, at[g]);
        at[g] = _mm512_mask_mov_epi32(at[g], live[g], next);
        live[g] = changed;  // a point at its leaf stays there: no more loads for it
        moved |= changed;
      }
      if (moved == 0) break;
    }
    for (int g = 0; g < G; ++g) {
      const std::size_t begin = first + g * lanes;
      if (begin >= m) break;
      alignas(64) std::uint32_t leaf[lanes];
      _mm512_store_si512(reinterpret_cast<__m512i*>(leaf), at[g]);
      const std::size_t k = std::min(lanes, m - begin);
      if (leaves)
        for (std::size_t j = 0; j < k; ++j) leaves[ids[begin + j]] = leaf[j];
      else
        for (std::size_t j = 0; j < k; ++j) votes[ids[begin + j]] += leaf_class[leaf[j]];
    }
  }
}

template <int G>
__attribute__((target("avx2"))) void walk_avx2(const PackedNode* nodes,
                                               const std::uint8_t* leaf_class, const TopLevels* top,
                                               int depth, unsigned feature_bits, const float* rows,
                                               std::size_t stride, unsigned feature_shift,
                                               const std::uint32_t* ids, std::size_t m,
                                               std::uint8_t* votes, std::uint32_t* leaves) {
  constexpr std::size_t lanes = 8;
  const __m256i one = _mm256_set1_epi32(1),
                feature_mask = _mm256_set1_epi32(static_cast<int>((1u << feature_bits) - 1u));
  const __m256i stride_v = _mm256_set1_epi32(static_cast<int>(stride));
  const __m128i shift = _mm_cvtsi32_si128(static_cast<int>(feature_bits));
  const __m128i feature_step = _mm_cvtsi32_si128(static_cast<int>(feature_shift));
  const __m256i lane_index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const float* thresholds = &nodes[0].threshold;
  const int* packed = reinterpret_cast<const int*>(&nodes[0].packed);
  for (std::size_t first = 0; first < m; first += G * lanes) {
    __m256i at[G], base[G], live[G];
    for (int g = 0; g < G; ++g) {
      const std::size_t begin = first + g * lanes;
      const int k = begin < m ? static_cast<int>(std::min(lanes, m - begin)) : 0;
      live[g] = _mm256_cmpgt_epi32(_mm256_set1_epi32(k), lane_index);
      const __m256i id =
          _mm256_maskload_epi32(reinterpret_cast<const int*>(ids + std::min(begin, m)), live[g]);
      base[g] = _mm256_mullo_epi32(id, stride_v);
      at[g] = _mm256_setzero_si256();
    }
    int steps = depth;
    if (top) {
      // The first three levels from registers (8-entry permutes), as in the AVX-512 walk.
      const __m256 top_thresholds = _mm256_loadu_ps(top->threshold);
      const __m256i top_features =
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(top->feature));
      __m256i slot[G];
      for (int g = 0; g < G; ++g) slot[g] = _mm256_setzero_si256();
      for (int step = 0; step < TopLevels::kLevels8; ++step)
        for (int g = 0; g < G; ++g) {
          const __m256 threshold = _mm256_permutevar8x32_ps(top_thresholds, slot[g]);
          const __m256i column = _mm256_add_epi32(
              base[g],
              _mm256_sll_epi32(_mm256_permutevar8x32_epi32(top_features, slot[g]), feature_step));
          const __m256 value = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), rows, column,
                                                        _mm256_castsi256_ps(live[g]), 4);
          const __m256i right = _mm256_and_si256(
              _mm256_castps_si256(_mm256_cmp_ps(value, threshold, _CMP_GT_OQ)), live[g]);
          // 2 slot + 1, plus 1 to the right (right is all ones there: subtracting it adds 1).
          slot[g] = _mm256_sub_epi32(_mm256_add_epi32(_mm256_slli_epi32(slot[g], 1), one), right);
        }
      const __m256i exits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(top->exit8));
      const __m256i first_exit = _mm256_set1_epi32(TopLevels::kFirstExit8);
      for (int g = 0; g < G; ++g)
        at[g] = _mm256_permutevar8x32_epi32(exits, _mm256_sub_epi32(slot[g], first_exit));
      steps = std::max(0, depth - TopLevels::kLevels8);
    }
    for (int step = 0; step < steps; ++step) {
      int moved = 0;
      for (int g = 0; g < G; ++g) {
        const __m256i slot = _mm256_slli_epi32(at[g], 1);
        const __m256 threshold = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), thresholds, slot,
                                                          _mm256_castsi256_ps(live[g]), 4);
        const __m256i word =
            _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), packed, slot, live[g], 4);
        const __m256i column = _mm256_add_epi32(
            base[g], _mm256_sll_epi32(_mm256_and_si256(word, feature_mask), feature_step));
        const __m256 value = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), rows, column,
                                                      _mm256_castsi256_ps(live[g]), 4);
        const __m256i right = _mm256_castps_si256(_mm256_cmp_ps(value, threshold, _CMP_GT_OQ));
        const __m256i next =
            _mm256_blendv_epi8(_mm256_add_epi32(at[g], one), _mm256_srl_epi32(word, shift), right);
        const __m256i changed = _mm256_andnot_si256(_mm256_cmpeq_epi32(next, at[g]), live[g]);
        // A lane that is not live keeps its node: blend it back.
        at[g] = _mm256_blendv_epi8(at[g], next, live[g]);
        live[g] = changed;
        moved |= _mm256_movemask_epi8(changed);
      }
      if (moved == 0) break;
    }
    for (int g = 0; g < G; ++g) {
      const std::size_t begin = first + g * lanes;
      if (begin >= m) break;
      alignas(32) std::uint32_t leaf[lanes];
      _mm256_store_si256(reinterpret_cast<__m256i*>(leaf), at[g]);
      const std::size_t k = std::min(lanes, m - begin);
      if (leaves)
        for (std::size_t j = 0; j < k; ++j) leaves[ids[begin + j]] = leaf[j];
      else
        for (std::size_t j = 0; j < k; ++j) votes[ids[begin + j]] += leaf_class[leaf[j]];
    }
  }
}

}  // namespace

namespace {

// Votes when `leaves` is null, else each point's leaf (simd_walk, simd_walk_to_leaves).
void walk(SimdLevel kernel, const PackedNode* nodes, const std::uint8_t* leaf_class,
          const TopLevels* top, int depth, unsigned feature_bits, const float* rows,
          std::size_t stride, unsigned feature_shift, const std::uint32_t* ids, std::size_t m,
          std::uint8_t* votes, std::uint32_t* leaves) {
  // Four registers in flight where there are enough points (their node loads overlap), two
  // for the rest.
  const std::size_t wide = kernel == SimdLevel::Avx512 ? 64 : 32, bulk = m / wide * wide;
  if (kernel == SimdLevel::Avx512) {
    walk_avx512<4>(nodes, leaf_class, top, depth, feature_bits, rows, stride, feature_shift, ids,
                   bulk, votes, leaves);
    walk_avx512<2>(nodes, leaf_class, top, depth, feature_bits, rows, stride, feature_shift,
                   ids + bulk, m - bulk, votes, leaves);
  } else if (kernel == SimdLevel::Avx2) {
    walk_avx2<4>(nodes, leaf_class, top, depth, feature_bits, rows, stride, feature_shift, ids,
                 bulk, votes, leaves);
    walk_avx2<2>(nodes, leaf_class, top, depth, feature_bits, rows, stride, feature_shift,
                 ids + bulk, m - bulk, votes, leaves);
  }
}

}  // namespace

void simd_walk(SimdLevel kernel, const PackedNode* nodes, const std::uint8_t* leaf_class,
               const TopLevels* top, int depth, unsigned feature_bits, const float* rows,
               std::size_t stride, unsigned feature_shift, const std::uint32_t* ids, std::size_t m,
               std::uint8_t* votes) {
  walk(kernel, nodes, leaf_class, top, depth, feature_bits, rows, stride, feature_shift, ids, m,
       votes, nullptr);
}

void simd_walk_to_leaves(SimdLevel kernel, const PackedNode* nodes, const TopLevels* top, int depth,
                         unsigned feature_bits, const float* rows, std::size_t stride,
                         unsigned feature_shift, const std::uint32_t* ids, std::size_t m,
                         std::uint32_t* leaves) {
  walk(kernel, nodes, nullptr, top, depth, feature_bits, rows, stride, feature_shift, ids, m,
       nullptr, leaves);
}

#else

void simd_walk(SimdLevel, const PackedNode*, const std::uint8_t*, const TopLevels*, int, unsigned,
               const float*, std::size_t, unsigned, const std::uint32_t*, std::size_t,
               std::uint8_t*) {}
void simd_walk_to_leaves(SimdLevel, const PackedNode*, const TopLevels*, int, unsigned,
                         const float*, std::size_t, unsigned, const std::uint32_t*, std::size_t,
                         std::uint32_t*) {}

#endif

}  // namespace handseg::detail
