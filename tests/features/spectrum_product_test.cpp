#include "handseg/features/spectrum_product.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

// Every kernel this CPU runs gives cv::mulSpectrums's floats, bit for bit, on values of very
// different magnitudes and signs and on a length that leaves a remainder for the scalar tail.
TEST(SpectrumProduct, EveryKernelEqualsOpenCvBitForBit) {
  cv::Mat a(37, 53, CV_32FC2), b(37, 53, CV_32FC2);
  cv::RNG rng(7);
  rng.fill(a, cv::RNG::NORMAL, 0, 1000);
  rng.fill(b, cv::RNG::NORMAL, 0, 1e-3);
  a.at<cv::Vec2f>(0, 0) = cv::Vec2f(1e30f, -3e-30f);  // far from 1, either way
  b.at<cv::Vec2f>(0, 0) = cv::Vec2f(7e-9f, 2e20f);
  cv::Mat want;
  cv::mulSpectrums(a, b, want, 0);
  for (const auto kernel : {detail::SimdWalk::None, detail::SimdWalk::Avx2, detail::SimdWalk::Avx512}) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_walk())) continue;
    cv::Mat got;
    multiply_spectra(a, b, got, kernel);
    ASSERT_EQ(got.size(), want.size());
    ASSERT_EQ(got.type(), CV_32FC2);
    EXPECT_EQ(std::memcmp(got.data, want.data, want.total() * want.elemSize()), 0) << "kernel " << static_cast<int>(kernel);
  }
}

TEST(SpectrumProduct, RejectsOtherInputs) {
  cv::Mat out;
  EXPECT_THROW(multiply_spectra(cv::Mat::zeros(4, 8, CV_32F), cv::Mat::zeros(4, 8, CV_32F), out), Error);
  EXPECT_THROW(multiply_spectra(cv::Mat::zeros(4, 8, CV_32FC2), cv::Mat::zeros(4, 9, CV_32FC2), out), Error);
}

}  // namespace
}  // namespace handseg
