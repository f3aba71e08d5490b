#pragma once
// GaborBank: 3 scales x 8 orientations x (Re, Im) = 48 texture features (§2.2, §3.2.1,
// (2.10), (3.13)-(3.18); docs/features.md). The transforms that compute the responses are in
// src/features/gabor_bank.cpp, those of some pixels only in
// src/features/gabor_at_pixels.cpp.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handseg/features/prepared_frame.hpp"

namespace handseg {

class GaborBank {
 public:
  static constexpr int kScales = 3;
  static constexpr int kOrientations = 8;
  static constexpr std::size_t kSize = kScales * kOrientations * 2;

  struct Parameters {
    double sigma_start = 2.0;  // smallest sigma, at scale i = 3 (§3.2.1)
    double gamma = 1.25;       // spatial aspect ratio
    int half_size = 15;        // L: the kernel is (2L+1) x (2L+1)
  };

  /// One kernel of the bank; scale i and orientation j count from 1 as in the thesis.
  struct Kernel {
    int scale = 1;
    int orientation = 1;
    double sigma = 0.0;
    double lambda = 0.0;
    double theta = 0.0;
  };

  GaborBank() = default;
  explicit GaborBank(const Parameters& parameters) : parameters_(parameters) {}
  const Parameters& parameters() const { return parameters_; }

  std::size_t size() const { return kSize; }
  bool uses_depth(std::size_t = 0) const { return false; }
  const char* group_name(std::size_t = 0) const { return "gabor"; }

  /// lambda_min of (3.14), read as the half-peak derivation it describes (docs/method.md).
  double lambda_min() const {
    const double pi = 3.14159265358979323846;
    return 1.0 / (0.5 - std::sqrt(std::log(2.0)) / (std::sqrt(2.0) * pi * parameters_.sigma_start));
  }

  /// (3.13), (3.15), (3.16).
  Kernel kernel(int scale, int orientation) const {
    const double pi = 3.14159265358979323846;
    const double step = std::pow(std::sqrt(2.0), 3 - scale);
    return {scale, orientation, parameters_.sigma_start * step, step * lambda_min(),
            pi * (orientation - 1) / kOrientations};
  }

  /// Feature i in the order of (3.17): scale, then orientation, then (Re, Im).
  static int scale_of(std::size_t i) { return static_cast<int>(i / (2 * kOrientations)) + 1; }
  static int orientation_of(std::size_t i) { return static_cast<int>((i / 2) % kOrientations) + 1; }
  static bool is_imaginary(std::size_t i) { return i % 2 == 1; }

  FeatureDescriptor descriptor(std::size_t i) const {
    FeatureDescriptor d;
    d.kind = FeatureDescriptor::Kind::PlaneSample;
    d.plane = static_cast<std::uint16_t>(plane::gabor + i);
    return d;
  }

  /// "gabor.s2.o3.im": thesis scale i and orientation j (from 1), real or imaginary part.
  std::string name(std::size_t i) const {
    return "gabor.s" + std::to_string(scale_of(i)) + ".o" + std::to_string(orientation_of(i)) +
           (is_imaginary(i) ? ".im" : ".re");
  }

  /// The real (psi = 0) or imaginary (psi = -pi/2) part of kernel (2.10), CV_64F. OpenCV's
  /// getGaborKernel computes exactly (2.10) without normalisation and stores it point-reflected,
  /// so cv::filter2D (a correlation) with it is the convolution of (3.18).
  cv::Mat kernel_part(std::size_t i) const {
    const Kernel k = kernel(scale_of(i), orientation_of(i));
    const int size = 2 * parameters_.half_size + 1;
    const double psi = is_imaginary(i) ? -3.14159265358979323846 / 2.0 : 0.0;
    return cv::getGaborKernel(cv::Size(size, size), k.sigma, k.theta, k.lambda, parameters_.gamma,
                              psi, CV_64F);
  }

  /// The greyscale image B of (3.18): 0.299 R + 0.587 G + 0.114 B with R, G, B in [0, 1]
  /// (ITU-R BT.601 weights as cv::cvtColor, but in double precision, not rounded to 8 bits).
  static cv::Mat greyscale(const cv::Mat& bgr) {
    cv::Mat grey(bgr.size(), CV_64F);
    for (int y = 0; y < bgr.rows; ++y) {
      const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
      double* out = grey.ptr<double>(y);
      for (int x = 0; x < bgr.cols; ++x) out[x] = grey_of(in[x]);
    }
    return grey;
  }
  static double grey_of(const cv::Vec3b& bgr) {
    return (0.299 * bgr[2] + 0.587 * bgr[1] + 0.114 * bgr[0]) / 255.0;
  }

  /// Computes the needed responses, border replicated: one forward DFT of the padded greyscale
  /// image shared by every kernel, then per (scale, orientation) one product with the (real)
  /// spectrum of the complex kernel Re + i Im and one inverse DFT, whose real and imaginary parts
  /// are the two responses. Equal to the direct convolution of (3.18) up to the DFT's rounding (a
  /// test checks 1e-5); the kernel spectra are cached in `out` for the next frames. Over an `area`,
  /// the transform covers the area and the L pixels around it (the frame's border replicated
  /// where they leave it, as for the whole frame), so the area's responses are the same
  /// convolution, up to rounding.
  void prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
               const std::optional<cv::Rect>& area = std::nullopt) const;

  /// The needed responses at the grid pixels (area.x + i step, area.y + j step) of `area` only,
  /// for the coarse-to-fine mask (docs/performance.md). A response sampled every `step` pixels
  /// is the inverse transform of its spectrum folded onto a step-times-smaller grid (the sum of
  /// its aliases), so one forward transform, one fold per kernel and transforms 1/step^2 the
  /// size give each grid value, (3.18)'s up to rounding. The planes' other pixels keep what
  /// they held, and the planes are not marked ready (`out.ready`). Returns false and computes
  /// nothing when no fast transform size is a multiple of `step`.
  bool prepare_grid(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
                    const cv::Rect& area, int step) const;

  /// The needed responses at (at least) the pixels of `area` where `where` (CV_8U, the frame's
  /// size) is non-zero: transforms of strips, bands of rows cut to the columns that hold such
  /// pixels (merged where the gap is narrower than a kernel), each the same convolution as the
  /// whole frame's up to rounding. Cheaper than the whole frame's transforms where the pixels
  /// are few and gathered, as the coarse-to-fine mask's undecided blocks are. Not marked ready.
  void prepare_where(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
                     const cv::Mat& where, const cv::Rect& area) const;

 private:
  // The transform's input: the greyscale image of `grown` as Re, its pixels outside the frame
  // replicating the frame's border (cv::BORDER_REPLICATE), zero beyond `grown` and in Im.
  // Written into a buffer kept from frame to frame.
  static void pad_greyscale(const Frame& frame, const cv::Rect& grown, const cv::Size& size,
                            cv::Mat& image, int threads);

  // The kernel spectra for transforms of `size`: the whole frame's and a few areas' sizes are
  // kept (a tracked RoI changes size from frame to frame).
  GaborSpectra& spectra_for(PreparedFrame& out, const cv::Size& size) const;
  // The spectrum of pair k in `spectra`, computed on first use. Not thread-safe for one k.
  const cv::Mat& kernel_spectrum(GaborSpectra& spectra, std::size_t k) const;

  // The (scale, orientation) pairs k whose planes 2k or 2k + 1 are needed.
  static std::vector<std::size_t> needed_pairs(const PlaneMask& needed);
  // Pair k's needed planes (null where not needed), made of the frame's size.
  static std::array<cv::Mat*, 2> planes_of_pair(std::size_t k, const PlaneMask& needed,
                                                PreparedFrame& out, cv::Size frame_size);
  // Copies the real and imaginary parts of `response` from `corner` on into `planes` over
  // `kept`, de-interleaved.
  static void write_responses(const cv::Mat& response, cv::Point corner, const cv::Rect& kept,
                              const std::array<cv::Mat*, 2>& planes);

  // The DFT of the complex kernel Re + i Im of pair k, point-reflected (filter2D's correlation
  // with getGaborKernel's kernel is the convolution of (3.18)) and wrapped around the origin,
  // times 1/N: the inverse transforms are unnormalised. Its real part only: Re is even and Im
  // odd, exactly so in float too, so the imaginary part is the transform's rounding
  // (spectrum_product.hpp).
  cv::Mat spectrum_of_kernel(std::size_t k, const ComplexDft& dft) const;

  Parameters parameters_;
};

}  // namespace handseg
