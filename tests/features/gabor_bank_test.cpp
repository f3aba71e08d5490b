#include "handseg/features/gabor_bank.hpp"

#include <gtest/gtest.h>

#include <complex>

#include "support/test_frames.hpp"

namespace handseg {
namespace {

// Kernel (2.10) straight from the formula, x the column and y the row offset.
std::complex<double> gabor_formula(double x, double y, double sigma, double theta, double lambda,
                                   double gamma) {
  const double pi = 3.14159265358979323846;
  const double xr = x * std::cos(theta) + y * std::sin(theta);
  const double yr = -x * std::sin(theta) + y * std::cos(theta);
  const double envelope = std::exp(-(xr * xr + gamma * gamma * yr * yr) / (2 * sigma * sigma));
  return envelope * std::exp(std::complex<double>(0.0, 2 * pi * xr / lambda));
}

// The 2-D convolution of (3.18) at one pixel: sum over k of B[p - k] h[k], border replicated.
std::complex<double> direct_convolution(const cv::Mat& grey, int px, int py, int half, double sigma,
                                        double theta, double lambda, double gamma) {
  std::complex<double> sum = 0.0;
  for (int ky = -half; ky <= half; ++ky)
    for (int kx = -half; kx <= half; ++kx) {
      const int x = std::min(std::max(px - kx, 0), grey.cols - 1);
      const int y = std::min(std::max(py - ky, 0), grey.rows - 1);
      sum += grey.at<double>(y, x) * gabor_formula(kx, ky, sigma, theta, lambda, gamma);
    }
  return sum;
}

// Every plane of the bank, prepared for `frame`.
PreparedFrame prepared_bank(const GaborBank& bank, const Frame& frame) {
  PreparedFrame prepared;
  prepared.rows = frame.rows();
  prepared.cols = frame.cols();
  PlaneMask all;
  all.set();
  bank.prepare(frame, all, prepared, 2);
  return prepared;
}

}  // namespace

TEST(GaborBank, ParametersOfSpec) {
  GaborBank bank;
  EXPECT_NEAR(bank.lambda_min(), 2.4612, 1e-4);
  const double sigmas[] = {4.0, 2.8284, 2.0}, lambdas[] = {4.9224, 3.4807, 2.4612};
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 8; ++j) {
      const auto k = bank.kernel(i, j);
      EXPECT_NEAR(k.sigma, sigmas[i - 1], 1e-4);
      EXPECT_NEAR(k.lambda, lambdas[i - 1], 1e-4);
      EXPECT_NEAR(k.theta, 3.14159265358979 * (j - 1) / 8, 1e-12);
    }
  EXPECT_EQ(bank.size(), 48u);
  EXPECT_EQ(bank.name(0), "gabor.s1.o1.re");
  EXPECT_EQ(bank.name(1), "gabor.s1.o1.im");
  EXPECT_EQ(bank.name(2 * 8 + 2 * 2 + 1), "gabor.s2.o3.im");
  EXPECT_EQ(bank.name(47), "gabor.s3.o8.im");
}

// Fig. 2.4's reference kernel (sigma = 2.8, lambda = 3.5, gamma = 1.25) is scale 2.
TEST(GaborBank, ScaleTwoIsTheThesisReferenceKernel) {
  const auto k = GaborBank().kernel(2, 1);
  EXPECT_NEAR(k.sigma, 2.8, 0.05);
  EXPECT_NEAR(k.lambda, 3.5, 0.05);
  EXPECT_DOUBLE_EQ(GaborBank().parameters().gamma, 1.25);
}

// The stored kernels are (2.10) point-reflected, so filter2D computes the convolution.
TEST(GaborBank, KernelsAreTheFormula) {
  GaborBank bank;
  for (std::size_t i : {0u, 7u, 21u, 40u, 47u}) {
    const cv::Mat kernel = bank.kernel_part(i);
    ASSERT_EQ(kernel.rows, 31);
    const auto k = bank.kernel(GaborBank::scale_of(i), GaborBank::orientation_of(i));
    for (int r = 0; r < 31; r += 3)
      for (int c = 0; c < 31; c += 5) {
        const auto h = gabor_formula(15 - c, 15 - r, k.sigma, k.theta, k.lambda, 1.25);
        EXPECT_NEAR(kernel.at<double>(r, c), GaborBank::is_imaginary(i) ? h.imag() : h.real(),
                    1e-12);
      }
  }
}

TEST(GaborBank, ResponsesEqualDirectConvolution) {
  // A small frame, and a VGA one: the shared DFT's rounding grows with the transform's size.
  for (const cv::Size size : {cv::Size(50, 40), cv::Size(640, 480)}) {
    const Frame frame = testing::random_frame(size.height, size.width, 9);
    GaborBank bank;
    const PreparedFrame prepared = prepared_bank(bank, frame);
    const cv::Mat grey = GaborBank::greyscale(frame.color);
    const int w = size.width - 1, h = size.height - 1;
    const int pixels[][2] = {{0, 0}, {w / 2, h / 2}, {w, h}, {3, h - 9}, {w - 5, 2}};
    for (std::size_t i = 0; i < 48; i += 5) {
      const auto k = bank.kernel(GaborBank::scale_of(i), GaborBank::orientation_of(i));
      for (const auto& p : pixels) {
        const auto expected =
            direct_convolution(grey, p[0], p[1], 15, k.sigma, k.theta, k.lambda, 1.25);
        const double want = GaborBank::is_imaginary(i) ? expected.imag() : expected.real();
        const float got = evaluate(prepared, bank.descriptor(i), p[0], p[1]);
        EXPECT_NEAR(got, want, 1e-5 * std::max(1.0, std::abs(want)))
            << bank.name(i) << " at " << size;
      }
    }
  }
}

// Over an area (a RoI), the responses come from a transform of the area and its surroundings:
// the same convolution, the frame's border replicated where the surroundings leave it.
TEST(GaborBank, AnAreasResponsesEqualDirectConvolution) {
  const Frame frame = testing::random_frame(120, 160, 4);
  const cv::Mat grey = GaborBank::greyscale(frame.color);
  GaborBank bank;
  PlaneMask all;
  all.set();
  PreparedFrame prepared;
  for (const cv::Rect area :
       {cv::Rect(0, 0, 40, 30), cv::Rect(60, 50, 45, 41), cv::Rect(130, 100, 30, 20),
        cv::Rect(60, 50, 45, 41)}) {  // the last again, from the cached spectra
    bank.prepare(frame, all, prepared, 2, area);
    const int pixels[][2] = {{area.x, area.y},
                             {area.x + area.width - 1, area.y + area.height - 1},
                             {area.x + area.width / 2, area.y + area.height / 3}};
    for (std::size_t i = 0; i < 48; i += 7) {
      const auto k = bank.kernel(GaborBank::scale_of(i), GaborBank::orientation_of(i));
      for (const auto& p : pixels) {
        const auto expected =
            direct_convolution(grey, p[0], p[1], 15, k.sigma, k.theta, k.lambda, 1.25);
        const double want = GaborBank::is_imaginary(i) ? expected.imag() : expected.real();
        EXPECT_NEAR(prepared.planes[plane::gabor + i].at<float>(p[1], p[0]), want,
                    1e-5 * std::max(1.0, std::abs(want)))
            << bank.name(i) << " at (" << p[0] << ", " << p[1] << ") of area " << area;
      }
    }
  }
}

// Appendix B: the response at theta + pi is the complex conjugate of the one at theta.
TEST(GaborBank, OppositeOrientationGivesTheConjugate) {
  const Frame frame = testing::random_frame(32, 32, 5);
  GaborBank bank;
  const PreparedFrame prepared = prepared_bank(bank, frame);
  const cv::Mat grey = GaborBank::greyscale(frame.color);
  for (int j = 1; j <= 8; ++j) {
    const auto k = bank.kernel(1, j);
    const auto opposite = direct_convolution(grey, 16, 16, 15, k.sigma,
                                             k.theta + 3.14159265358979323846, k.lambda, 1.25);
    const std::size_t re = static_cast<std::size_t>(2 * (j - 1));
    EXPECT_NEAR(evaluate(prepared, bank.descriptor(re), 16, 16), opposite.real(), 1e-4);
    EXPECT_NEAR(evaluate(prepared, bank.descriptor(re + 1), 16, 16), -opposite.imag(), 1e-4);
  }
}

TEST(GaborBank, PreparesOnlyWhatIsNeeded) {
  const Frame frame = testing::random_frame(16, 16, 2);
  PreparedFrame prepared;
  PlaneMask needed;
  needed.set(plane::gabor + 5);
  GaborBank().prepare(frame, needed, prepared, 1);
  EXPECT_TRUE(prepared.ready[plane::gabor + 5]);
  EXPECT_EQ(prepared.ready.count(), 1u);
  EXPECT_TRUE(prepared.planes[plane::gabor + 4].empty());
}

}  // namespace handseg
