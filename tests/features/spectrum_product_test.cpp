#include "features/spectrum_product.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

// Every kernel this CPU runs gives cv::mulSpectrums's floats for a factor with a zero imaginary
// part, on values of very different magnitudes and signs and on a length that leaves a
// remainder for the scalar tail.
TEST(SpectrumProduct, EveryKernelEqualsOpenCvWithARealFactor) {
  cv::Mat a(37, 53, CV_32FC2), k(37, 53, CV_32F);
  cv::RNG rng(7);
  rng.fill(a, cv::RNG::NORMAL, 0, 1000);
  rng.fill(k, cv::RNG::NORMAL, 0, 1e-3);
  a.at<cv::Vec2f>(0, 0) = cv::Vec2f(1e30f, -3e-30f);  // far from 1, either way
  k.at<float>(0, 0) = 7e-9f;
  a.at<cv::Vec2f>(36, 52) = cv::Vec2f(-2.5f, 4.0f);  // the last value, in the scalar tail
  k.at<float>(36, 52) = -3.0f;
  cv::Mat factor, want;
  cv::merge(std::vector<cv::Mat>{k, cv::Mat::zeros(k.size(), CV_32F)}, factor);
  cv::mulSpectrums(a, factor, want, 0);
  int kernels = 0;
  for (const auto kernel :
       {detail::SimdLevel::None, detail::SimdLevel::Avx2, detail::SimdLevel::Avx512}) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level())) continue;
    ++kernels;
    cv::Mat got;
    multiply_by_real_spectrum(a, k, got, kernel);
    ASSERT_EQ(got.size(), want.size());
    ASSERT_EQ(got.type(), CV_32FC2);
    const float* g = got.ptr<float>();
    const float* w = want.ptr<float>();
    for (std::size_t i = 0; i < 2 * want.total(); ++i)  // == : a zero's sign may differ
      ASSERT_EQ(g[i], w[i]) << "kernel " << static_cast<int>(kernel) << ", float " << i;
  }
  EXPECT_GE(kernels, 1);
}

TEST(SpectrumProduct, RejectsOtherInputs) {
  cv::Mat out;
  EXPECT_THROW(
      multiply_by_real_spectrum(cv::Mat::zeros(4, 8, CV_32F), cv::Mat::zeros(4, 8, CV_32F), out),
      Error);
  EXPECT_THROW(multiply_by_real_spectrum(cv::Mat::zeros(4, 8, CV_32FC2),
                                         cv::Mat::zeros(4, 8, CV_32FC2), out),
               Error);
  EXPECT_THROW(
      multiply_by_real_spectrum(cv::Mat::zeros(4, 8, CV_32FC2), cv::Mat::zeros(4, 9, CV_32F), out),
      Error);
}

}  // namespace
}  // namespace handseg
