#include "features/color_rows.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/features/color_space.hpp"

namespace handseg {
namespace {

using detail::SimdLevel;

// The 65536 colors of one red level, as a row of BGR pixels.
std::vector<std::uint8_t> colors_of_red(int red) {
  std::vector<std::uint8_t> bgr(3 * 65536);
  for (int i = 0; i < 65536; ++i) {
    bgr[3 * i] = static_cast<std::uint8_t>(i & 255);
    bgr[3 * i + 1] = static_cast<std::uint8_t>(i >> 8);
    bgr[3 * i + 2] = static_cast<std::uint8_t>(red);
  }
  return bgr;
}

struct Planes {
  std::vector<float> c[3] = {std::vector<float>(65536), std::vector<float>(65536),
                             std::vector<float>(65536)};
};

using RowKernel = void (*)(const std::uint8_t*, int, float*, float*, float*, SimdLevel);

Planes convert(RowKernel row, const std::vector<std::uint8_t>& bgr, SimdLevel kernel) {
  Planes p;
  row(bgr.data(), 65536, p.c[0].data(), p.c[1].data(), p.c[2].data(), kernel);
  return p;
}

bool same_bits(const Planes& a, const Planes& b) {
  for (int k = 0; k < 3; ++k)
    if (std::memcmp(a.c[k].data(), b.c[k].data(), 65536 * sizeof(float)) != 0) return false;
  return true;
}

// Every one of the 2^24 colors: the AVX2 kernel's floats are the scalar kernel's, bit for bit,
// in both spaces (so a model's planes do not depend on the CPU).
TEST(ColorRows, TheAvx2KernelGivesTheScalarKernelsValuesForEveryColor) {
  if (detail::best_simd_level() == SimdLevel::None) GTEST_SKIP() << "this CPU has no AVX2";
  for (int red = 0; red < 256; ++red) {
    const std::vector<std::uint8_t> bgr = colors_of_red(red);
    ASSERT_TRUE(same_bits(convert(detail::hsv_row, bgr, SimdLevel::None),
                          convert(detail::hsv_row, bgr, SimdLevel::Avx2)))
        << "HSV, red " << red;
    ASSERT_TRUE(same_bits(convert(detail::lab_row, bgr, SimdLevel::None),
                          convert(detail::lab_row, bgr, SimdLevel::Avx2)))
        << "CIELAB, red " << red;
  }
}

// HSV's rows are HsvSpace::convert exactly. CIELAB's are LabSpace::convert's (std::cbrt) but
// for a few hundred of the 3 x 2^24 values, each within one unit in the last place of the float,
// or within 2.5e-13 where a* or b* of a grey is near 0 (a grey's f(X/Xn) and f(Y/Yn) are equal up
// to the cube root's rounding).
TEST(ColorRows, AreTheFormulasValuesForEveryColor) {
  long lab_differs = 0;
  for (int red = 0; red < 256; ++red) {
    const std::vector<std::uint8_t> bgr = colors_of_red(red);
    const Planes hsv = convert(detail::hsv_row, bgr, detail::best_simd_level());
    const Planes lab = convert(detail::lab_row, bgr, detail::best_simd_level());
    for (int i = 0; i < 65536; ++i) {
      const double r = bgr[3 * i + 2] / 255.0, g = bgr[3 * i + 1] / 255.0, b = bgr[3 * i] / 255.0;
      const ColorTriplet h = HsvSpace::convert(r, g, b), l = LabSpace::convert(r, g, b);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(hsv.c[k][static_cast<std::size_t>(i)], static_cast<float>(h[k]))
            << "HSV channel " << k << " of color " << i << ", red " << red;
        const float ours = lab.c[k][static_cast<std::size_t>(i)];
        const float theirs = static_cast<float>(l[k]);
        if (ours == theirs) continue;
        ++lab_differs;
        ASSERT_TRUE(ours == std::nextafter(theirs, HUGE_VALF) ||
                    ours == std::nextafter(theirs, -HUGE_VALF) || std::abs(ours - theirs) < 2.5e-13)
            << "CIELAB channel " << k << " of color " << i << ", red " << red << ": " << ours
            << " against " << theirs;
      }
    }
  }
  EXPECT_LT(lab_differs, 1000);
}

// Over (2.8)'s range of c above epsilon and a little beyond.
TEST(ColorRows, TheCubeRootIsWithinAFewUnitsInTheLastPlaceOfStdCbrt) {
  double worst = 0;
  for (double c = 1.0 / 512; c <= 1.0001; c += 1.0 / 65536 / 3.3) {
    const double want = std::cbrt(c);
    const double error = std::abs(detail::cube_root(c) - want) / want;
    worst = std::max(worst, error);
    ASSERT_LE(error, 1e-15) << "at " << c;  // a few units in the last place
  }
  EXPECT_GT(worst, 0.0);  // not std::cbrt itself
  EXPECT_EQ(detail::cube_root(1.0), 1.0);
  EXPECT_EQ(detail::cube_root(0.125), 0.5);
}

TEST(ColorRows, RefuseAKernelThisCpuCannotRun) {
  const SimdLevel best = detail::best_simd_level();
  if (best == SimdLevel::Avx512) GTEST_SKIP() << "this CPU runs every kernel";
  const auto above = static_cast<SimdLevel>(static_cast<int>(best) + 1);
  std::uint8_t bgr[3] = {1, 2, 3};
  float c[3];
  EXPECT_THROW(detail::hsv_row(bgr, 1, &c[0], &c[1], &c[2], above), Error);
  EXPECT_THROW(detail::lab_row(bgr, 1, &c[0], &c[1], &c[2], above), Error);
}

}  // namespace
}  // namespace handseg
