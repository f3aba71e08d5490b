#include "handseg/features/spectrum_product.hpp"

#include "handseg/core/error.hpp"
#include "x86_intrinsics.hpp"

namespace handseg {
namespace {

// The reference: the arithmetic of cv::mulSpectrums for one complex pair.
void multiply_scalar(const float* a, const float* b, float* out, std::size_t from, std::size_t n) {
  for (std::size_t i = from; i < n; ++i) {
    const double ar = a[2 * i], ai = a[2 * i + 1], br = b[2 * i], bi = b[2 * i + 1];
    out[2 * i] = static_cast<float>(ar * br - ai * bi);
    out[2 * i + 1] = static_cast<float>(ar * bi + ai * br);
  }
}

#ifdef HANDSEG_X86_SIMD
// Four complex values per step: (ar br - ai bi, ar bi + ai br) in double, rounded to float.
__attribute__((target("avx512f"))) void multiply_avx512(const float* a, const float* b, float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m512d x = _mm512_cvtps_pd(_mm256_loadu_ps(a + 2 * i));
    const __m512d y = _mm512_cvtps_pd(_mm256_loadu_ps(b + 2 * i));
    const __m512d p = _mm512_mul_pd(_mm512_movedup_pd(x), y);                                  // ar br, ar bi
    const __m512d q = _mm512_mul_pd(_mm512_permute_pd(x, 0xff), _mm512_permute_pd(y, 0x55));  // ai bi, ai br
    const __m512d sum = _mm512_mask_sub_pd(_mm512_add_pd(p, q), 0x55, p, q);                  // even lanes p - q
    _mm256_storeu_ps(out + 2 * i, _mm512_cvtpd_ps(sum));
  }
  multiply_scalar(a, b, out, i, n);
}

// Two complex values per step.
__attribute__((target("avx2"))) void multiply_avx2(const float* a, const float* b, float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    const __m256d x = _mm256_cvtps_pd(_mm_loadu_ps(a + 2 * i));
    const __m256d y = _mm256_cvtps_pd(_mm_loadu_ps(b + 2 * i));
    const __m256d p = _mm256_mul_pd(_mm256_movedup_pd(x), y);
    const __m256d q = _mm256_mul_pd(_mm256_permute_pd(x, 0xf), _mm256_permute_pd(y, 0x5));
    _mm_storeu_ps(out + 2 * i, _mm256_cvtpd_ps(_mm256_addsub_pd(p, q)));  // even lanes p - q
  }
  multiply_scalar(a, b, out, i, n);
}
#endif

}  // namespace

void multiply_spectra(const cv::Mat& a, const cv::Mat& b, cv::Mat& out, detail::SimdWalk kernel) {
  if (a.type() != CV_32FC2 || b.type() != CV_32FC2 || a.size() != b.size() || !a.isContinuous() || !b.isContinuous())
    throw Error("multiply_spectra: the spectra must be continuous CV_32FC2 matrices of one size");
  if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_walk()))
    throw Error("multiply_spectra: this CPU cannot run the requested SIMD kernel");
  out.create(a.size(), CV_32FC2);
  const auto* x = a.ptr<float>();
  const auto* y = b.ptr<float>();
  auto* z = out.ptr<float>();
  const std::size_t n = a.total();
#ifdef HANDSEG_X86_SIMD
  if (kernel == detail::SimdWalk::Avx512) return multiply_avx512(x, y, z, n);
  if (kernel == detail::SimdWalk::Avx2) return multiply_avx2(x, y, z, n);
#endif
  multiply_scalar(x, y, z, 0, n);
}

}  // namespace handseg
