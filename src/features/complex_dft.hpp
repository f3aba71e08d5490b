#pragma once
// ComplexDft: the 2-D complex DFT of one size that the Gabor bank runs 25 times a frame. Built
// with FFTW (HANDSEG_WITH_FFTW), it is FFTW's single-precision transform, rows then columns,
// planned with FFTW_ESTIMATE (a measured plan could differ from run to run, and so could the
// rounding of every Gabor response); otherwise OpenCV's cv::dft, which is slower
// (BM_InverseDft against BM_InverseDft_OpenCv; docs/performance.md).

#include <opencv2/core.hpp>

#include <memory>

namespace handseg {

class ComplexDft {
 public:
  /// Plans transforms of `size` (columns x rows). Throws handseg::Error for an empty size.
  explicit ComplexDft(cv::Size size);
  ~ComplexDft();
  ComplexDft(const ComplexDft&) = delete;
  ComplexDft& operator=(const ComplexDft&) = delete;

  cv::Size size() const { return size_; }

  /// out = DFT(in), exponent -2 pi i; `in` is CV_32FC2 of size(), continuous; `out` is
  /// (re)allocated and must not share `in`'s data. Unnormalised. Thread-safe.
  void forward(const cv::Mat& in, cv::Mat& out) const;
  /// out = the inverse transform without the 1/N (exponent +2 pi i). Thread-safe.
  void inverse(const cv::Mat& in, cv::Mat& out) const;

  /// The smallest size at least `at_least` (each side) that this backend transforms fast.
  static cv::Size fast_size(cv::Size at_least);
  /// "fftw" or "opencv": which transform this build uses.
  static const char* backend();

 private:
  void run(bool inverse, const cv::Mat& in, cv::Mat& out) const;

  struct Plans;
  cv::Size size_;
  std::unique_ptr<Plans> plans_;  // FFTW's plans; null with OpenCV's transform
};

}  // namespace handseg
