#include "forest/simd_binning.hpp"

#include "core/x86_intrinsics.hpp"

namespace handseg::detail {
namespace {

void bin_row_scalar(const float* last, const float* padded, std::size_t cols, const float* values,
                    std::uint8_t* out) {
  for (std::size_t c = 0; c < cols; ++c)
    out[c] = bin_of(last + 16 * c, padded + 256 * c, values[c]);
}

#ifdef HANDSEG_X86_SIMD
// The count of the 16 values at p below v. Sorted edges: the count is also the first index
// whose edge is >= v, as the scalar search finds.
__attribute__((target("avx512f,popcnt"))) inline unsigned below_avx512(const float* p, __m512 v) {
  return static_cast<unsigned>(
      __builtin_popcount(_mm512_cmp_ps_mask(_mm512_loadu_ps(p), v, _CMP_LT_OQ)));
}

__attribute__((target("avx512f,popcnt"))) void bin_row_avx512(const float* last,
                                                              const float* padded, std::size_t cols,
                                                              const float* values,
                                                              std::uint8_t* out) {
  for (std::size_t c = 0; c < cols; ++c) {
    const __m512 v = _mm512_set1_ps(values[c]);
    const unsigned block = below_avx512(last + 16 * c, v);
    out[c] = static_cast<std::uint8_t>(16 * block + below_avx512(padded + 256 * c + 16 * block, v));
  }
}

__attribute__((target("avx2,popcnt"))) inline unsigned below_avx2(const float* p, __m256 v) {
  const unsigned low =
      static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(p), v, _CMP_LT_OQ)));
  const unsigned high = static_cast<unsigned>(
      _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(p + 8), v, _CMP_LT_OQ)));
  return static_cast<unsigned>(__builtin_popcount(low | high << 8));
}

__attribute__((target("avx2,popcnt"))) void bin_row_avx2(const float* last, const float* padded,
                                                         std::size_t cols, const float* values,
                                                         std::uint8_t* out) {
  for (std::size_t c = 0; c < cols; ++c) {
    const __m256 v = _mm256_set1_ps(values[c]);
    const unsigned block = below_avx2(last + 16 * c, v);
    out[c] = static_cast<std::uint8_t>(16 * block + below_avx2(padded + 256 * c + 16 * block, v));
  }
}
#endif

}  // namespace

void bin_row(SimdLevel kernel, const float* last, const float* padded, std::size_t cols,
             const float* values, std::uint8_t* out) {
#ifdef HANDSEG_X86_SIMD
  if (kernel == SimdLevel::Avx512) return bin_row_avx512(last, padded, cols, values, out);
  if (kernel == SimdLevel::Avx2) return bin_row_avx2(last, padded, cols, values, out);
#endif
  bin_row_scalar(last, padded, cols, values, out);
}

}  // namespace handseg::detail
