#pragma once
// The Gabor bank's product of the image's spectrum with a kernel's, element by element. The
// complex kernel Re + i Im of (2.10) is Hermitian once point-reflected and wrapped around the
// origin (Re is even, Im odd: h(-x) = conj(h(x))), so its spectrum is real; the bank keeps
// only that real part (half the memory, and half the bytes each frame reads) and the product
// is (a_re k, a_im k). Each is one float product, so every kernel rounds alike and gives
// cv::mulSpectrums's value with a zero imaginary part; a test compares each kernel with it.

#include <opencv2/core.hpp>

#include "core/simd_level.hpp"

namespace handseg {

/// out = a * k per element, for a continuous CV_32FC2 matrix `a` and a continuous CV_32F matrix
/// `k` of the same size (out is (re)allocated). `kernel` picks the SIMD kernel (the widest this
/// CPU runs by default); throws handseg::Error for inputs of another type or size, or a kernel
/// this CPU cannot run.
void multiply_by_real_spectrum(const cv::Mat& a, const cv::Mat& k, cv::Mat& out,
                               detail::SimdLevel kernel = detail::best_simd_level());

}  // namespace handseg
