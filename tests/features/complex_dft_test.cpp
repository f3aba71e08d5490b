#include "features/complex_dft.hpp"

#include <gtest/gtest.h>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

cv::Mat random_complex(cv::Size size, int seed) {
  cv::Mat m(size, CV_32FC2);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, -1.0, 1.0);
  return m;
}

// The largest |a - b| over both channels, relative to the largest |b|.
double relative_difference(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_INF) / cv::norm(b, cv::NORM_INF);
}

// Whatever the backend, both directions are cv::dft's unnormalised transforms, element for
// element: sign of the exponent, rows against columns, non-square and odd sizes.
TEST(ComplexDft, BothDirectionsEqualOpenCvsTransform) {
  for (const cv::Size size :
       {cv::Size(720, 512), cv::Size(225, 240), cv::Size(45, 16), cv::Size(7, 3)}) {
    SCOPED_TRACE(std::to_string(size.width) + " x " + std::to_string(size.height) + " with " +
                 ComplexDft::backend());
    const ComplexDft dft(size);
    const cv::Mat in = random_complex(size, size.width);
    cv::Mat ours, reference;
    dft.forward(in, ours);
    cv::dft(in, reference, cv::DFT_COMPLEX_OUTPUT);
    EXPECT_LT(relative_difference(ours, reference), 1e-5);
    dft.inverse(in, ours);
    cv::dft(in, reference, cv::DFT_COMPLEX_OUTPUT | cv::DFT_INVERSE);
    EXPECT_LT(relative_difference(ours, reference), 1e-5);
  }
}

TEST(ComplexDft, FastSizesAreAtLeastTheRequestAndSmooth) {
  for (const cv::Size request :
       {cv::Size(670, 510), cv::Size(207, 207), cv::Size(1, 1), cv::Size(97, 131)}) {
    const cv::Size s = ComplexDft::fast_size(request);
    EXPECT_GE(s.width, request.width);
    EXPECT_GE(s.height, request.height);
    EXPECT_LE(s.width, request.width * 5 / 4 + 8);  // never far above the request
    EXPECT_LE(s.height, request.height * 5 / 4 + 8);
    for (int n : {s.width, s.height}) {
      for (int p : {2, 3, 5})
        while (n % p == 0) n /= p;
      EXPECT_EQ(n, 1) << "a transform size with a prime factor above 5";
    }
  }
}

TEST(ComplexDft, RejectsAWrongInput) {
  const ComplexDft dft(cv::Size(8, 4));
  cv::Mat out;
  EXPECT_THROW(dft.forward(cv::Mat::zeros(4, 8, CV_32F), out), Error);    // one channel
  EXPECT_THROW(dft.forward(cv::Mat::zeros(5, 8, CV_32FC2), out), Error);  // wrong size
  cv::Mat same = cv::Mat::zeros(4, 8, CV_32FC2);
  EXPECT_THROW(dft.inverse(same, same), Error);  // in place
  cv::Mat wide = cv::Mat::zeros(4, 9, CV_32FC2);
  EXPECT_THROW(dft.forward(wide(cv::Rect(0, 0, 8, 4)), out), Error);  // not continuous
  EXPECT_THROW(ComplexDft(cv::Size(0, 4)), Error);
}

}  // namespace
}  // namespace handseg
