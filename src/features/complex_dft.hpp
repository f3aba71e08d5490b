#pragma once
// ComplexDft: the 2-D complex DFT of one size that the Gabor bank runs 25 times a frame. Built
// with FFTW (HANDSEG_WITH_FFTW), it is FFTW's single-precision transform planned with
// FFTW_ESTIMATE (a measured plan could differ from run to run, and so could the rounding of
// every Gabor response); otherwise OpenCV's cv::dft, which is slower (BM_InverseDft against
// BM_InverseDft_OpenCv; docs/performance.md).
//
// The spectrum is kept transposed: a transform of W x H (columns x rows) has a spectrum of H
// columns and W rows, entry (row kx, column ky). Both passes then run along contiguous rows,
// with one blocked transpose between them: a column pass strided by a row maps a column onto
// few cache sets at widths with many twos (640 x 512 took 6.4 ms so, against 0.83 ms with the
// transpose; BM_InverseDft), and sides with one odd factor are FFTW's fastest. The Gabor bank
// only multiplies spectra element by element, so it needs no other layout.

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

  /// The size of a spectrum: size() transposed.
  cv::Size spectrum_size() const { return {size_.height, size_.width}; }

  /// spectrum = DFT(in) transposed, exponent -2 pi i, unnormalised; `in` is a continuous
  /// CV_32FC2 matrix of size(). `spectrum` and `scratch` are (re)allocated and must share no
  /// data with `in` or each other. Thread-safe (each call with its own matrices).
  void forward(const cv::Mat& in, cv::Mat& spectrum, cv::Mat& scratch) const;
  /// out = the inverse transform of a spectrum_size() `spectrum` without the 1/N (exponent
  /// +2 pi i), of size(). Thread-safe.
  void inverse(const cv::Mat& spectrum, cv::Mat& out, cv::Mat& scratch) const;

  /// The smallest size at least `at_least` (each side) that this backend transforms fast.
  static cv::Size fast_size(cv::Size at_least);
  /// "fftw" or "opencv": which transform this build uses.
  static const char* backend();

 private:
  struct Plans;
  cv::Size size_;
  std::unique_ptr<Plans> plans_;  // FFTW's plans; null with OpenCV's transform
};

}  // namespace handseg
