#pragma once
// The HSV and CIELAB planes of a row of 8-bit BGR pixels, four at a time with AVX2 where the CPU
// has it (docs/features.md, "Color spaces"). Every kernel gives the same values to the last bit:
// the same IEEE operations in the same order, no fused multiply-add (this file's source is
// compiled with -ffp-contract=off), so training and segmenting, and every CPU, see one plane.

#include <cstdint>

#include "core/simd_level.hpp"

namespace handseg::detail {

/// HsvSpace::convert of each of the `n` BGR pixels at `bgr`, as float, into the three rows.
void hsv_row(const std::uint8_t* bgr, int n, float* h, float* s, float* v,
             SimdLevel kernel = best_simd_level());

/// LabSpace::convert of each pixel with the cube root of cube_root(), as float.
void lab_row(const std::uint8_t* bgr, int n, float* l, float* a, float* b,
             SimdLevel kernel = best_simd_level());

/// The cube root of c in [1/512, 1.0001], which holds (2.8)'s c > 0.008856: reduced by powers of
/// 8 into [0.125, 1], then Newton's iteration for 1 / cbrt from a cubic, one correction of the
/// root. Within a few units in the last place of std::cbrt (1e-15), and without a division.
double cube_root(double c);

}  // namespace handseg::detail
