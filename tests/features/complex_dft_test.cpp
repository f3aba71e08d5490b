#include "features/complex_dft.hpp"

#include <gtest/gtest.h>

#include <string>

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
// element, the spectrum transposed: sign of the exponent, rows against columns, non-square and
// odd sizes; and the inverse of the forward transform is the input times the size.
TEST(ComplexDft, BothDirectionsEqualOpenCvsTransformWithTheSpectrumTransposed) {
  for (const cv::Size size : {cv::Size(720, 512), cv::Size(672, 512), cv::Size(225, 240),
                              cv::Size(45, 16), cv::Size(7, 3)}) {
    SCOPED_TRACE(std::to_string(size.width) + " x " + std::to_string(size.height) + " with " +
                 ComplexDft::backend());
    const ComplexDft dft(size);
    EXPECT_EQ(dft.spectrum_size(), cv::Size(size.height, size.width));
    const cv::Mat in = random_complex(size, size.width);
    cv::Mat ours, scratch, reference, transposed;
    dft.forward(in, ours, scratch);
    cv::dft(in, reference, cv::DFT_COMPLEX_OUTPUT);
    cv::transpose(reference, transposed);
    EXPECT_LT(relative_difference(ours, transposed), 1e-5);
    cv::Mat back;
    dft.inverse(ours, back, scratch);
    EXPECT_LT(relative_difference(back / (size.area()), in), 1e-5);
    const cv::Mat spectrum = random_complex(dft.spectrum_size(), size.height);
    dft.inverse(spectrum, ours, scratch);
    cv::transpose(spectrum, transposed);
    cv::dft(transposed, reference, cv::DFT_COMPLEX_OUTPUT | cv::DFT_INVERSE);
    EXPECT_LT(relative_difference(ours, reference), 1e-5);
  }
}

TEST(ComplexDft, FastSizesAreAtLeastTheRequestAndSmooth) {
  for (const cv::Size request : {cv::Size(670, 510), cv::Size(207, 207), cv::Size(1, 1),
                                 cv::Size(97, 131), cv::Size(385, 1310)}) {
    const cv::Size s = ComplexDft::fast_size(request);
    EXPECT_GE(s.width, request.width);
    EXPECT_GE(s.height, request.height);
    EXPECT_LE(s.width, request.width * 4 / 3 + 8);  // never far above the request
    EXPECT_LE(s.height, request.height * 4 / 3 + 8);
    for (int n : {s.width, s.height}) {
      for (int p : {2, 3, 5, 7})
        while (n % p == 0) n /= p;
      EXPECT_EQ(n, 1) << "a transform size with a prime factor above 7";
    }
  }
  if (std::string(ComplexDft::backend()) == "fftw") {  // a 640x480 frame with the Gabor margin
    EXPECT_EQ(ComplexDft::fast_size(cv::Size(670, 510)), cv::Size(672, 512));
  }
}

TEST(ComplexDft, RejectsAWrongInput) {
  const ComplexDft dft(cv::Size(8, 4));
  cv::Mat out, scratch;
  EXPECT_THROW(dft.forward(cv::Mat::zeros(4, 8, CV_32F), out, scratch), Error);    // one channel
  EXPECT_THROW(dft.forward(cv::Mat::zeros(5, 8, CV_32FC2), out, scratch), Error);  // wrong size
  // A spectrum is the transform's size transposed.
  EXPECT_THROW(dft.inverse(cv::Mat::zeros(4, 8, CV_32FC2), out, scratch), Error);
  cv::Mat same = cv::Mat::zeros(8, 4, CV_32FC2);
  EXPECT_THROW(dft.inverse(same, same, scratch), Error);  // in place
  cv::Mat other = cv::Mat::zeros(4, 8, CV_32FC2);
  EXPECT_THROW(dft.inverse(same, other, other), Error);  // the output as scratch
  cv::Mat wide = cv::Mat::zeros(4, 9, CV_32FC2);
  EXPECT_THROW(dft.forward(wide(cv::Rect(0, 0, 8, 4)), out, scratch), Error);  // not continuous
  EXPECT_THROW(ComplexDft(cv::Size(0, 4)), Error);
}

}  // namespace
}  // namespace handseg
