#pragma once
// The Gabor bank's product of two spectra, element by element: the value cv::mulSpectrums(a, b,
// out, 0) gives, bit for bit, with AVX-512 or AVX2 where the CPU has them. OpenCV computes each
// product in double and rounds it to float once; a product of two floats is exact in double, so
// every order of the operations (and a fused multiply-add) rounds the same way, and so do the
// vector kernels. A test compares each kernel this CPU runs with cv::mulSpectrums.

#include <opencv2/core.hpp>

#include "handseg/forest/simd_walk.hpp"

namespace handseg {

/// out = a * b per element, for continuous CV_32FC2 matrices of one size (out is (re)allocated).
/// `kernel` picks the SIMD kernel (the widest this CPU runs by default); throws handseg::Error for
/// inputs of another type or size, or a kernel this CPU cannot run.
void multiply_spectra(const cv::Mat& a, const cv::Mat& b, cv::Mat& out,
                      detail::SimdWalk kernel = detail::best_simd_walk());

}  // namespace handseg
