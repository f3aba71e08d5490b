#include "features/simd_depth_features.hpp"

#include <algorithm>

#include "core/x86_intrinsics.hpp"

namespace handseg::detail {

#ifdef HANDSEG_X86_SIMD
namespace {

// The bordered copy's depth at (x + dx, y + dy) for a packed shift dx | dy << 16, clamped into
// the border. (A function, not a lambda: a lambda does not take its caller's target.)
__attribute__((target("avx512f"), always_inline)) inline __m512i probe_avx512(
    const ProbeTableView& t, __mmask16 live, __m512i x, __m512i y, __m512i packed) {
  const __m512i one = _mm512_set1_epi32(1), low = _mm512_set1_epi32(-1);
  const __m512i dx = _mm512_srai_epi32(_mm512_slli_epi32(packed, 16), 16);
  const __m512i dy = _mm512_srai_epi32(packed, 16);
  const __m512i px =
      _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(x, dx), low), _mm512_set1_epi32(t.cols));
  const __m512i py =
      _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(y, dy), low), _mm512_set1_epi32(t.rows));
  const __m512i at =
      _mm512_add_epi32(_mm512_mullo_epi32(_mm512_add_epi32(py, one), _mm512_set1_epi32(t.stride)),
                       _mm512_add_epi32(px, one));
  return _mm512_and_si512(
      _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), live, at, t.probes, 2),
      _mm512_set1_epi32(0xffff));
}

// probe_avx512 where the 16 pixels are a run (x0, x0 + 1, ...) and share one shift, as
// neighbouring pixels mostly do (a shift is a probe offset over the depth, rounded): when the
// run's probes lie inside the bordered copy they are 16 neighbouring depths, one load instead of
// a gather. The same values: the clamp changes nothing there.
__attribute__((target("avx512f"), always_inline)) inline __m512i run_probe_avx512(
    const ProbeTableView& t, bool run, int x0, __mmask16 live, __m512i x, __m512i y, int row,
    __m512i packed) {
  const int first = _mm_cvtsi128_si32(_mm512_castsi512_si128(packed));
  if (run && _mm512_cmpneq_epi32_mask(packed, _mm512_set1_epi32(first)) == 0) {
    const auto shift = static_cast<std::uint32_t>(first);
    const int dx = static_cast<std::int16_t>(shift & 0xffffu),
              dy = static_cast<std::int16_t>(shift >> 16);
    const int px = x0 + dx, py = std::min(std::max(row + dy, -1), t.rows);
    if (px >= -1 && px + 15 <= t.cols)
      return _mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(
          t.probes + static_cast<std::ptrdiff_t>(py + 1) * t.stride + px + 1)));
  }
  return probe_avx512(t, live, x, y, packed);
}

__attribute__((target("avx2"), always_inline)) inline __m256i probe_avx2(const ProbeTableView& t,
                                                                         __m256i live, __m256i x,
                                                                         __m256i y,
                                                                         __m256i packed) {
  const __m256i one = _mm256_set1_epi32(1), low = _mm256_set1_epi32(-1);
  const __m256i dx = _mm256_srai_epi32(_mm256_slli_epi32(packed, 16), 16);
  const __m256i dy = _mm256_srai_epi32(packed, 16);
  const __m256i px =
      _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(x, dx), low), _mm256_set1_epi32(t.cols));
  const __m256i py =
      _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(y, dy), low), _mm256_set1_epi32(t.rows));
  const __m256i at =
      _mm256_add_epi32(_mm256_mullo_epi32(_mm256_add_epi32(py, one), _mm256_set1_epi32(t.stride)),
                       _mm256_add_epi32(px, one));
  return _mm256_and_si256(
      _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), reinterpret_cast<const int*>(t.probes),
                                  at, live, 2),
      _mm256_set1_epi32(0xffff));
}

// run_probe_avx512 for 8 pixels.
__attribute__((target("avx2"), always_inline)) inline __m256i run_probe_avx2(
    const ProbeTableView& t, bool run, int x0, __m256i live, __m256i x, __m256i y, int row,
    __m256i packed) {
  const int first = _mm_cvtsi128_si32(_mm256_castsi256_si128(packed));
  if (run && _mm256_movemask_epi8(_mm256_cmpeq_epi32(packed, _mm256_set1_epi32(first))) == -1) {
    const auto shift = static_cast<std::uint32_t>(first);
    const int dx = static_cast<std::int16_t>(shift & 0xffffu),
              dy = static_cast<std::int16_t>(shift >> 16);
    const int px = x0 + dx, py = std::min(std::max(row + dy, -1), t.rows);
    if (px >= -1 && px + 7 <= t.cols)
      return _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(
          t.probes + static_cast<std::ptrdiff_t>(py + 1) * t.stride + px + 1)));
  }
  return probe_avx2(t, live, x, y, packed);
}

__attribute__((target("avx512f"))) void depth_avx512(const ProbeTableView& t, std::size_t features,
                                                     const std::int32_t* shift_rows,
                                                     const std::int32_t* xs, int y, std::size_t n,
                                                     const std::uint16_t* out_rows, float* out,
                                                     std::size_t out_stride) {
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i row = _mm512_set1_epi32(y);
  for (std::size_t first = 0; first < n; first += 16) {
    const __mmask16 live =
        static_cast<__mmask16>((1u << std::min<std::size_t>(16, n - first)) - 1u);
    const __m512i x = _mm512_maskz_loadu_epi32(live, xs + first);
    const __m512i shifts = _mm512_maskz_loadu_epi32(live, shift_rows + first);
    const bool run = live == 0xffff && xs[first + 15] - xs[first] == 15;
    const int x0 = xs[first];
    const __m512i own = run_probe_avx512(t, run, x0, live, x, row, y, zero);
    for (std::size_t k = 0; k < features; ++k) {
      const __m512i u = _mm512_add_epi32(shifts, _mm512_set1_epi32(static_cast<int>(2 * k)));
      const __m512i first_probe =
          (t.own[k] & 1u)
              ? own
              : run_probe_avx512(t, run, x0, live, x, row, y,
                                 _mm512_mask_i32gather_epi32(zero, live, u, t.shifts, 4));
      const __m512i second_probe =
          (t.own[k] & 2u)
              ? own
              : run_probe_avx512(
                    t, run, x0, live, x, row, y,
                    _mm512_mask_i32gather_epi32(zero, live, _mm512_add_epi32(u, one), t.shifts, 4));
      _mm512_mask_storeu_ps(out + out_rows[k] * out_stride + first, live,
                            _mm512_cvtepi32_ps(_mm512_sub_epi32(first_probe, second_probe)));
    }
  }
}

__attribute__((target("avx2"))) void depth_avx2(const ProbeTableView& t, std::size_t features,
                                                const std::int32_t* shift_rows,
                                                const std::int32_t* xs, int y, std::size_t n,
                                                const std::uint16_t* out_rows, float* out,
                                                std::size_t out_stride) {
  const __m256i one = _mm256_set1_epi32(1), zero = _mm256_setzero_si256();
  const __m256i row = _mm256_set1_epi32(y);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const int* shift_table = reinterpret_cast<const int*>(t.shifts);
  for (std::size_t first = 0; first < n; first += 8) {
    const __m256i live = _mm256_cmpgt_epi32(
        _mm256_set1_epi32(static_cast<int>(std::min<std::size_t>(8, n - first))), lane);
    const __m256i x = _mm256_maskload_epi32(xs + first, live);
    const __m256i shifts = _mm256_maskload_epi32(shift_rows + first, live);
    const bool run = n - first >= 8 && xs[first + 7] - xs[first] == 7;
    const int x0 = xs[first];
    const __m256i own = run_probe_avx2(t, run, x0, live, x, row, y, zero);
    for (std::size_t k = 0; k < features; ++k) {
      const __m256i u = _mm256_add_epi32(shifts, _mm256_set1_epi32(static_cast<int>(2 * k)));
      const __m256i first_probe =
          (t.own[k] & 1u)
              ? own
              : run_probe_avx2(t, run, x0, live, x, row, y,
                               _mm256_mask_i32gather_epi32(zero, shift_table, u, live, 4));
      const __m256i second_probe =
          (t.own[k] & 2u)
              ? own
              : run_probe_avx2(t, run, x0, live, x, row, y,
                               _mm256_mask_i32gather_epi32(zero, shift_table,
                                                           _mm256_add_epi32(u, one), live, 4));
      _mm256_maskstore_ps(out + out_rows[k] * out_stride + first, live,
                          _mm256_cvtepi32_ps(_mm256_sub_epi32(first_probe, second_probe)));
    }
  }
}

}  // namespace

void simd_depth_features(SimdLevel kernel, const ProbeTableView& table, std::size_t features,
                         const std::int32_t* shift_rows, const std::int32_t* xs, int y,
                         std::size_t n, const std::uint16_t* out_rows, float* out,
                         std::size_t out_stride) {
  if (kernel == SimdLevel::Avx512)
    depth_avx512(table, features, shift_rows, xs, y, n, out_rows, out, out_stride);
  else if (kernel == SimdLevel::Avx2)
    depth_avx2(table, features, shift_rows, xs, y, n, out_rows, out, out_stride);
}

#else

void simd_depth_features(SimdLevel, const ProbeTableView&, std::size_t, const std::int32_t*,
                         const std::int32_t*, int, std::size_t, const std::uint16_t*, float*,
                         std::size_t) {}

#endif

}  // namespace handseg::detail
