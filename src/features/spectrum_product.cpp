#include "features/spectrum_product.hpp"

#include "handseg/core/error.hpp"
#include "core/x86_intrinsics.hpp"

namespace handseg {
namespace {

void multiply_scalar(const float* a, const float* k, float* out, std::size_t from, std::size_t n) {
  for (std::size_t i = from; i < n; ++i) {
    out[2 * i] = a[2 * i] * k[i];
    out[2 * i + 1] = a[2 * i + 1] * k[i];
  }
}

#ifdef HANDSEG_X86_SIMD
// Eight complex values per step: each real factor twice, beside its value's Re and Im.
__attribute__((target("avx512f"))) void multiply_avx512(const float* a, const float* k, float* out,
                                                        std::size_t n) {
  const __m512i twice = _mm512_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m512 factor =
        _mm512_permutexvar_ps(twice, _mm512_castps256_ps512(_mm256_loadu_ps(k + i)));
    _mm512_storeu_ps(out + 2 * i, _mm512_mul_ps(_mm512_loadu_ps(a + 2 * i), factor));
  }
  multiply_scalar(a, k, out, i, n);
}

// Four complex values per step.
__attribute__((target("avx2"))) void multiply_avx2(const float* a, const float* k, float* out,
                                                   std::size_t n) {
  const __m256i twice = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256 factor =
        _mm256_permutevar8x32_ps(_mm256_castps128_ps256(_mm_loadu_ps(k + i)), twice);
    _mm256_storeu_ps(out + 2 * i, _mm256_mul_ps(_mm256_loadu_ps(a + 2 * i), factor));
  }
  multiply_scalar(a, k, out, i, n);
}
#endif

}  // namespace

void multiply_by_real_spectrum(const cv::Mat& a, const cv::Mat& k, cv::Mat& out,
                               detail::SimdLevel kernel) {
  if (a.type() != CV_32FC2 || k.type() != CV_32F || a.size() != k.size() || !a.isContinuous() ||
      !k.isContinuous())
    throw Error(
        "multiply_by_real_spectrum: the spectrum must be a continuous CV_32FC2 matrix and the "
        "factor a "
        "continuous CV_32F one of the same size");
  if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level()))
    throw Error("multiply_by_real_spectrum: this CPU cannot run the requested SIMD kernel");
  out.create(a.size(), CV_32FC2);
  const auto* x = a.ptr<float>();
  const auto* y = k.ptr<float>();
  auto* z = out.ptr<float>();
  const std::size_t n = a.total();
#ifdef HANDSEG_X86_SIMD
  if (kernel == detail::SimdLevel::Avx512) return multiply_avx512(x, y, z, n);
  if (kernel == detail::SimdLevel::Avx2) return multiply_avx2(x, y, z, n);
#endif
  multiply_scalar(x, y, z, 0, n);
}

}  // namespace handseg
