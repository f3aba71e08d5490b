// HSV and CIELAB rows (color_rows.hpp): a scalar kernel and an AVX2 one that follow the same
// operations in the same order, so that their values are equal to the last bit. No FMA: the
// AVX2 kernel is compiled for "avx2" alone, and this file with -ffp-contract=off.

#include "features/color_rows.hpp"

#include <array>
#include <string>

#include "core/x86_intrinsics.hpp"
#include "handseg/core/error.hpp"
#include "handseg/features/color_space.hpp"

namespace handseg::detail {
namespace {

// k / 255 for every 8-bit value: R, G, B in [0, 1] as the formulas take them (a constant
// expression's division rounds as the run-time one does).
constexpr std::array<double, 256> kUnitLevels = [] {
  std::array<double, 256> l{};
  for (int k = 0; k < 256; ++k) l[static_cast<std::size_t>(k)] = k / 255.0;
  return l;
}();

// The cubic's coefficients: 1 / cbrt(c) on [0.125, 1] within 2 %, so that four Newton steps
// reach double precision.
constexpr double kGuess0 = 2.3349, kGuess1 = -3.2163, kGuess2 = 2.9211, kGuess3 = 1.0399;
constexpr double kThird = 1.0 / 3.0;

double lab_f(double c) {  // (2.8)
  const double linear = (LabSpace::kappa * c + 16.0) / 116.0;
  const double root = cube_root(c);
  return c > LabSpace::epsilon ? root : linear;
}

void hsv_scalar(const std::uint8_t* bgr, int from, int n, float* h, float* s, float* v) {
  const auto& unit = kUnitLevels;
  for (int x = from; x < n; ++x) {
    const std::uint8_t* p = bgr + 3 * x;
    const ColorTriplet c = HsvSpace::convert(unit[p[2]], unit[p[1]], unit[p[0]]);
    h[x] = static_cast<float>(c[0]);
    s[x] = static_cast<float>(c[1]);
    v[x] = static_cast<float>(c[2]);
  }
}

void lab_scalar(const std::uint8_t* bgr, int from, int n, float* l, float* a, float* b) {
  const auto& unit = kUnitLevels;
  for (int x = from; x < n; ++x) {
    const std::uint8_t* p = bgr + 3 * x;
    const ColorTriplet xyz = rgb_to_xyz(unit[p[2]], unit[p[1]], unit[p[0]]);
    const double fx = lab_f(xyz[0] / LabSpace::white_x), fy = lab_f(xyz[1] / LabSpace::white_y),
                 fz = lab_f(xyz[2] / LabSpace::white_z);
    l[x] = static_cast<float>(116.0 * fy - 16.0);
    a[x] = static_cast<float>(500.0 * (fx - fy));
    b[x] = static_cast<float>(200.0 * (fy - fz));
  }
}

#ifdef HANDSEG_X86_SIMD
// One channel of four pixels, as the scalar kernel reads it.
__attribute__((target("avx2"), always_inline)) inline __m256d channel(const std::uint8_t* p,
                                                                      int c) {
  const auto& unit = kUnitLevels;
  return _mm256_setr_pd(unit[p[c]], unit[p[3 + c]], unit[p[6 + c]], unit[p[9 + c]]);
}

__attribute__((target("avx2"), always_inline)) inline void store(const __m256d value, float* out) {
  _mm_storeu_ps(out, _mm256_cvtpd_ps(value));
}

// cube_root, four at a time.
__attribute__((target("avx2"), always_inline)) inline __m256d cube_root_avx2(__m256d c) {
  const __m256d eighth = _mm256_set1_pd(0.125), eight = _mm256_set1_pd(8.0),
                half = _mm256_set1_pd(0.5), four = _mm256_set1_pd(4.0),
                third = _mm256_set1_pd(kThird);
  __m256d scale = _mm256_set1_pd(1.0);
  for (int step = 0; step < 2; ++step) {
    const __m256d small = _mm256_cmp_pd(c, eighth, _CMP_LT_OQ);
    c = _mm256_blendv_pd(c, _mm256_mul_pd(c, eight), small);
    scale = _mm256_blendv_pd(scale, _mm256_mul_pd(scale, half), small);
  }
  __m256d y = _mm256_sub_pd(_mm256_set1_pd(kGuess2), _mm256_mul_pd(c, _mm256_set1_pd(kGuess3)));
  y = _mm256_add_pd(_mm256_set1_pd(kGuess1), _mm256_mul_pd(c, y));
  y = _mm256_add_pd(_mm256_set1_pd(kGuess0), _mm256_mul_pd(c, y));
  for (int step = 0; step < 4; ++step) {
    const __m256d cube = _mm256_mul_pd(_mm256_mul_pd(y, y), y);
    y = _mm256_mul_pd(_mm256_mul_pd(y, _mm256_sub_pd(four, _mm256_mul_pd(c, cube))), third);
  }
  const __m256d y2 = _mm256_mul_pd(y, y);
  __m256d root = _mm256_mul_pd(c, y2);
  const __m256d excess = _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(root, root), root), c);
  root = _mm256_sub_pd(root, _mm256_mul_pd(_mm256_mul_pd(excess, y2), third));
  return _mm256_mul_pd(root, scale);
}

__attribute__((target("avx2"), always_inline)) inline __m256d lab_f_avx2(__m256d c) {
  const __m256d linear = _mm256_div_pd(
      _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(LabSpace::kappa), c), _mm256_set1_pd(16.0)),
      _mm256_set1_pd(116.0));
  const __m256d above = _mm256_cmp_pd(c, _mm256_set1_pd(LabSpace::epsilon), _CMP_GT_OQ);
  return _mm256_blendv_pd(linear, cube_root_avx2(c), above);
}

// a * x + b * y + c * z, in rgb_to_xyz's order of sums.
__attribute__((target("avx2"), always_inline)) inline __m256d sum3(double a, __m256d x, double b,
                                                                   __m256d y, double c, __m256d z) {
  return _mm256_add_pd(
      _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(a), x), _mm256_mul_pd(_mm256_set1_pd(b), y)),
      _mm256_mul_pd(_mm256_set1_pd(c), z));
}

__attribute__((target("avx2"))) void lab_avx2(const std::uint8_t* bgr, int n, float* l, float* a,
                                              float* b) {
  int x = 0;
  for (; x + 4 <= n; x += 4) {
    const std::uint8_t* p = bgr + 3 * x;
    const __m256d blue = channel(p, 0), green = channel(p, 1), red = channel(p, 2);
    const __m256d cx = sum3(0.412453, red, 0.357580, green, 0.180423, blue);
    const __m256d cy = sum3(0.212671, red, 0.715160, green, 0.072169, blue);
    const __m256d cz = _mm256_add_pd(
        _mm256_mul_pd(_mm256_set1_pd(0.019334), red),
        _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(0.119193), green),
                      _mm256_mul_pd(_mm256_set1_pd(0.950227), blue)));  // rgb_to_xyz's Z
    const __m256d fx = lab_f_avx2(_mm256_div_pd(cx, _mm256_set1_pd(LabSpace::white_x)));
    const __m256d fy = lab_f_avx2(_mm256_div_pd(cy, _mm256_set1_pd(LabSpace::white_y)));
    const __m256d fz = lab_f_avx2(_mm256_div_pd(cz, _mm256_set1_pd(LabSpace::white_z)));
    store(_mm256_sub_pd(_mm256_mul_pd(_mm256_set1_pd(116.0), fy), _mm256_set1_pd(16.0)), l + x);
    store(_mm256_mul_pd(_mm256_set1_pd(500.0), _mm256_sub_pd(fx, fy)), a + x);
    store(_mm256_mul_pd(_mm256_set1_pd(200.0), _mm256_sub_pd(fy, fz)), b + x);
  }
  lab_scalar(bgr, x, n, l, a, b);
}

// HsvSpace::convert, four at a time: every branch computed, the lanes' own taken (a division by
// a zero range gives lanes that are not taken).
__attribute__((target("avx2"))) void hsv_avx2(const std::uint8_t* bgr, int n, float* h, float* s,
                                              float* v) {
  const __m256d zero = _mm256_setzero_pd(), two = _mm256_set1_pd(2.0), four = _mm256_set1_pd(4.0),
                six = _mm256_set1_pd(6.0);
  int x = 0;
  for (; x + 4 <= n; x += 4) {
    const std::uint8_t* p = bgr + 3 * x;
    const __m256d b = channel(p, 0), g = channel(p, 1), r = channel(p, 2);
    const __m256d high = _mm256_max_pd(_mm256_max_pd(r, g), b);
    const __m256d low = _mm256_min_pd(_mm256_min_pd(r, g), b);
    const __m256d range = _mm256_sub_pd(high, low);
    const __m256d saturation =
        _mm256_blendv_pd(zero, _mm256_div_pd(range, high), _mm256_cmp_pd(high, zero, _CMP_GT_OQ));
    const __m256d rn = _mm256_div_pd(_mm256_sub_pd(high, r), range);
    const __m256d gn = _mm256_div_pd(_mm256_sub_pd(high, g), range);
    const __m256d bn = _mm256_div_pd(_mm256_sub_pd(high, b), range);
    const __m256d when_green = _mm256_add_pd(_mm256_sub_pd(rn, bn), two);
    const __m256d when_blue = _mm256_add_pd(_mm256_sub_pd(gn, rn), four);
    __m256d hue6 = _mm256_blendv_pd(when_blue, when_green, _mm256_cmp_pd(g, high, _CMP_EQ_OQ));
    hue6 = _mm256_blendv_pd(hue6, _mm256_sub_pd(bn, gn), _mm256_cmp_pd(r, high, _CMP_EQ_OQ));
    hue6 = _mm256_blendv_pd(hue6, _mm256_add_pd(hue6, six), _mm256_cmp_pd(hue6, zero, _CMP_LT_OQ));
    const __m256d hue =
        _mm256_blendv_pd(zero, _mm256_div_pd(hue6, six), _mm256_cmp_pd(range, zero, _CMP_GT_OQ));
    store(hue, h + x);
    store(saturation, s + x);
    store(high, v + x);
  }
  hsv_scalar(bgr, x, n, h, s, v);
}
#endif

using RowKernel = void (*)(const std::uint8_t*, int, float*, float*, float*);
using ScalarKernel = void (*)(const std::uint8_t*, int, int, float*, float*, float*);
#ifdef HANDSEG_X86_SIMD
constexpr RowKernel kHsvAvx2 = hsv_avx2, kLabAvx2 = lab_avx2;
#else
constexpr RowKernel kHsvAvx2 = nullptr, kLabAvx2 = nullptr;
#endif

// The AVX2 kernel unless `kernel` is None (or there is none), else the scalar one.
void run_row(const char* what, SimdLevel kernel, RowKernel avx2, ScalarKernel scalar,
             const std::uint8_t* bgr, int n, float* c0, float* c1, float* c2) {
  if (static_cast<int>(kernel) > static_cast<int>(best_simd_level()))
    throw Error(std::string(what) + ": this CPU cannot run the requested SIMD kernel");
  if (kernel != SimdLevel::None && avx2) return avx2(bgr, n, c0, c1, c2);
  scalar(bgr, 0, n, c0, c1, c2);
}

}  // namespace

double cube_root(double c) {
  double scale = 1.0;
  for (int step = 0; step < 2; ++step) {  // exact: powers of two
    const bool small = c < 0.125;
    c = small ? c * 8.0 : c;
    scale = small ? scale * 0.5 : scale;
  }
  double y = kGuess2 - c * kGuess3;
  y = kGuess1 + c * y;
  y = kGuess0 + c * y;
  for (int step = 0; step < 4; ++step) {
    const double cube = y * y * y;
    y = y * (4.0 - c * cube) * kThird;
  }
  const double y2 = y * y;
  double root = c * y2;
  const double excess = root * root * root - c;
  root = root - excess * y2 * kThird;
  return root * scale;
}

void hsv_row(const std::uint8_t* bgr, int n, float* h, float* s, float* v, SimdLevel kernel) {
  run_row("hsv_row", kernel, kHsvAvx2, hsv_scalar, bgr, n, h, s, v);
}

void lab_row(const std::uint8_t* bgr, int n, float* l, float* a, float* b, SimdLevel kernel) {
  run_row("lab_row", kernel, kLabAvx2, lab_scalar, bgr, n, l, a, b);
}

}  // namespace handseg::detail

namespace handseg {

void HsvSpace::convert_row(const std::uint8_t* bgr, int n, float* h, float* s, float* v) {
  detail::hsv_row(bgr, n, h, s, v);
}

void LabSpace::convert_row(const std::uint8_t* bgr, int n, float* l, float* a, float* b) {
  detail::lab_row(bgr, n, l, a, b);
}

}  // namespace handseg
