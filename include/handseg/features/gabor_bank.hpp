#pragma once
// GaborBank: 3 scales x 8 orientations x (Re, Im) = 48 texture features (§2.2, §3.2.1,
// (2.10), (3.13)-(3.18); docs/features.md).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/parallel.hpp"
#include "handseg/features/complex_dft.hpp"
#include "handseg/features/prepared_frame.hpp"
#include "handseg/features/spectrum_product.hpp"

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
  bool uses_depth() const { return false; }
  const char* group_name() const { return "gabor"; }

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
  static double grey_of(const cv::Vec3b& bgr) { return (0.299 * bgr[2] + 0.587 * bgr[1] + 0.114 * bgr[0]) / 255.0; }

  /// Computes the needed responses, border replicated: one forward DFT of the padded greyscale
  /// image shared by every kernel, then per (scale, orientation) one product with the (real)
  /// spectrum of the complex kernel Re + i Im and one inverse DFT, whose real and imaginary parts are the
  /// two responses. Equal to the direct convolution of (3.18) up to the DFT's rounding (a test
  /// checks 1e-5); the kernel spectra are cached in `out` for the next frames. Over an `area`,
  /// the transform covers the area and the L pixels around it (the frame's border replicated
  /// where they leave it, as for the whole frame), so the area's responses are the same
  /// convolution, up to rounding.
  void prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
               const std::optional<cv::Rect>& area = std::nullopt) const {
    std::vector<std::size_t> pairs;  // kernel k = (scale, orientation) gives planes 2k and 2k + 1
    for (std::size_t k = 0; k < kSize / 2; ++k)
      if (needed[plane::gabor + 2 * k] || needed[plane::gabor + 2 * k + 1]) pairs.push_back(k);
    const cv::Rect kept = area_to_prepare(frame, area);
    if (pairs.empty() || kept.empty()) return;
    const int L = parameters_.half_size;
    const cv::Rect grown(kept.x - L, kept.y - L, kept.width + 2 * L, kept.height + 2 * L);
    // The circular convolution equals the linear one on the kept area as long as the transform
    // is at least as large as the padded image (the kernel reaches L pixels, the padding is L).
    // An area's size is rounded up to 32 first, so that areas of similar sizes share spectra.
    const bool whole = kept.size() == frame.color.size();
    auto rounded = [whole](int n) { return whole ? n : (n + 31) / 32 * 32; };
    const cv::Size size = ComplexDft::fast_size(cv::Size(rounded(grown.width), rounded(grown.height)));
    GaborSpectra& cached = spectra_for(out, size);
    const ComplexDft& dft = *cached.dft;
    pad_greyscale(frame, grown, size, out.gabor_image, threads);
    cv::Mat& spectrum = out.gabor_spectrum;
    dft.forward(out.gabor_image, spectrum);
    // Pairs are dealt to the workers in turn, each with its own product and response buffers,
    // kept from frame to frame.
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), pairs.size());
    if (out.gabor_scratch.size() < workers) out.gabor_scratch.resize(workers);
    parallel_for(workers, threads, [&](std::size_t worker) {
      cv::Mat& product = out.gabor_scratch[worker][0];
      cv::Mat& response = out.gabor_scratch[worker][1];
      for (std::size_t w = worker; w < pairs.size(); w += workers) {
        const std::size_t k = pairs[w];
        cv::Mat& kernel_spectrum = cached.spectra[k];
        if (kernel_spectrum.empty()) kernel_spectrum = spectrum_of_kernel(k, dft);
        multiply_by_real_spectrum(spectrum, kernel_spectrum, product);
        dft.inverse(product, response);  // the 1/N is in the kernel's spectrum
        cv::Mat* planes[2] = {nullptr, nullptr};
        for (int part = 0; part < 2; ++part) {
          if (!needed[plane::gabor + 2 * k + part]) continue;
          planes[part] = &create_plane(out, static_cast<std::uint16_t>(plane::gabor + 2 * k + part), frame.color.size());
        }
        for (int y = 0; y < kept.height; ++y) {  // the real and imaginary parts, de-interleaved
          const float* r = response.ptr<float>(y + L) + 2 * L;
          for (int part = 0; part < 2; ++part)
            if (planes[part]) {
              float* o = planes[part]->ptr<float>(kept.y + y) + kept.x;
              for (int x = 0; x < kept.width; ++x) o[x] = r[2 * x + part];
            }
        }
      }
    });
    for (std::size_t k : pairs)
      for (std::size_t part = 0; part < 2; ++part)
        if (needed[plane::gabor + 2 * k + part]) out.ready.set(plane::gabor + 2 * k + part);
  }

 private:
  // The transform's input: the greyscale image of `grown` as Re, its pixels outside the frame
  // replicating the frame's border (cv::BORDER_REPLICATE), zero beyond `grown` and in Im.
  // Written into a buffer kept from frame to frame.
  static void pad_greyscale(const Frame& frame, const cv::Rect& grown, const cv::Size& size, cv::Mat& image,
                            int threads) {
    image.create(size, CV_32FC2);
    parallel_ranges(static_cast<std::size_t>(size.height), threads, [&](std::size_t begin, std::size_t end) {
      for (int y = static_cast<int>(begin); y < static_cast<int>(end); ++y) {
        float* row = image.ptr<float>(y);
        std::fill(row, row + 2 * size.width, 0.0f);
        if (y >= grown.height) continue;
        const cv::Vec3b* in = frame.color.ptr<cv::Vec3b>(std::clamp(grown.y + y, 0, frame.rows() - 1));
        for (int x = 0; x < grown.width; ++x)
          row[2 * x] = static_cast<float>(grey_of(in[std::clamp(grown.x + x, 0, frame.cols() - 1)]));
      }
    });
  }

  // The kernel spectra for transforms of `size`: the whole frame's and a few areas' sizes are
  // kept (a tracked RoI changes size from frame to frame).
  GaborSpectra& spectra_for(PreparedFrame& out, const cv::Size& size) const {
    constexpr std::size_t kept_sizes = 4;
    auto& cache = out.gabor_spectra;
    for (std::size_t i = 0; i < cache.size(); ++i)
      if (cache[i].dft->size() == size && cache[i].half_size == parameters_.half_size) {
        std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(i), cache.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return cache.front();
      }
    if (cache.size() >= kept_sizes) cache.pop_back();
    cache.insert(cache.begin(), GaborSpectra{parameters_.half_size, std::make_shared<const ComplexDft>(size),
                                             std::vector<cv::Mat>(kSize / 2)});
    return cache.front();
  }

  // The DFT of the complex kernel Re + i Im of pair k, point-reflected (filter2D's correlation
  // with getGaborKernel's kernel is the convolution of (3.18)) and wrapped around the origin,
  // times 1/N: the inverse transforms are unnormalised. Its real part only: Re is even and Im
  // odd, exactly so in float too, so the imaginary part is the transform's rounding
  // (spectrum_product.hpp).
  cv::Mat spectrum_of_kernel(std::size_t k, const ComplexDft& dft) const {
    const cv::Size size = dft.size();
    const cv::Mat re = kernel_part(2 * k), im = kernel_part(2 * k + 1);
    const int L = parameters_.half_size;
    cv::Mat wrapped = cv::Mat::zeros(size, CV_32FC2);
    for (int r = 0; r < re.rows; ++r)
      for (int c = 0; c < re.cols; ++c) {
        const int y = ((L - r) % size.height + size.height) % size.height;
        const int x = ((L - c) % size.width + size.width) % size.width;
        wrapped.at<cv::Vec2f>(y, x) = cv::Vec2f(static_cast<float>(re.at<double>(r, c)), static_cast<float>(im.at<double>(r, c)));
      }
    cv::Mat spectrum, real;
    dft.forward(wrapped, spectrum);
    cv::extractChannel(spectrum, real, 0);
    real *= 1.0 / (static_cast<double>(size.width) * size.height);
    return real;
  }

  Parameters parameters_;
};

}  // namespace handseg
