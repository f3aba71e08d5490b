// GaborBank's engine: the shared forward DFT, the cached kernel spectra, one product and one
// inverse DFT per kernel pair (docs/features.md).

#include "handseg/features/gabor_bank.hpp"

#include <algorithm>

#include "features/complex_dft.hpp"
#include "features/spectrum_product.hpp"
#include "handseg/core/parallel.hpp"

namespace handseg {

void GaborBank::prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out,
                        int threads, const std::optional<cv::Rect>& area) const {
  const std::vector<std::size_t> pairs = needed_pairs(needed);
  const cv::Rect kept = area_to_prepare(frame, area);
  if (pairs.empty() || kept.empty()) return;
  const int L = parameters_.half_size;
  const cv::Rect grown(kept.x - L, kept.y - L, kept.width + 2 * L, kept.height + 2 * L);
  // The circular convolution equals the linear one on the kept area as long as the transform
  // is at least as large as the padded image (the kernel reaches L pixels, the padding is L).
  // An area's size is rounded up to 32 first, so that areas of similar sizes share spectra.
  const bool whole = kept.size() == frame.color.size();
  auto rounded = [whole](int n) { return whole ? n : (n + 31) / 32 * 32; };
  const cv::Size size =
      ComplexDft::fast_size(cv::Size(rounded(grown.width), rounded(grown.height)));
  GaborSpectra& cached = spectra_for(out, size);
  const ComplexDft& dft = *cached.dft;
  // Pairs are dealt to the workers in turn, each with its own product, response and scratch
  // buffers, kept from frame to frame.
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), pairs.size());
  if (out.gabor_scratch.size() < workers) out.gabor_scratch.resize(workers);
  pad_greyscale(frame, grown, size, out.gabor_image, threads);
  cv::Mat& spectrum = out.gabor_spectrum;
  dft.forward(out.gabor_image, spectrum, out.gabor_scratch[0][2]);
  parallel_for(workers, threads, [&](std::size_t worker) {
    cv::Mat& product = out.gabor_scratch[worker][0];
    cv::Mat& response = out.gabor_scratch[worker][1];
    cv::Mat& scratch = out.gabor_scratch[worker][2];
    for (std::size_t w = worker; w < pairs.size(); w += workers) {
      const std::size_t k = pairs[w];
      multiply_by_real_spectrum(spectrum, kernel_spectrum(cached, k), product);
      dft.inverse(product, response, scratch);  // the 1/N is in the kernel's spectrum
      write_responses(response, cv::Point(L, L), kept,
                      planes_of_pair(k, needed, out, frame.color.size()));
    }
  });
  for (std::size_t k : pairs)
    for (std::size_t part = 0; part < 2; ++part)
      if (needed[plane::gabor + 2 * k + part]) out.ready.set(plane::gabor + 2 * k + part);
}

std::vector<std::size_t> GaborBank::needed_pairs(const PlaneMask& needed) {
  std::vector<std::size_t> pairs;  // kernel k = (scale, orientation) gives planes 2k and 2k + 1
  for (std::size_t k = 0; k < kSize / 2; ++k)
    if (needed[plane::gabor + 2 * k] || needed[plane::gabor + 2 * k + 1]) pairs.push_back(k);
  return pairs;
}

std::array<cv::Mat*, 2> GaborBank::planes_of_pair(std::size_t k, const PlaneMask& needed,
                                                  PreparedFrame& out, cv::Size frame_size) {
  std::array<cv::Mat*, 2> planes{nullptr, nullptr};
  for (std::size_t part = 0; part < 2; ++part)
    if (needed[plane::gabor + 2 * k + part])
      planes[part] =
          &create_plane(out, static_cast<std::uint16_t>(plane::gabor + 2 * k + part), frame_size);
  return planes;
}

void GaborBank::write_responses(const cv::Mat& response, cv::Point corner, const cv::Rect& kept,
                                const std::array<cv::Mat*, 2>& planes) {
  for (int y = 0; y < kept.height; ++y) {
    const float* r = response.ptr<float>(corner.y + y) + 2 * corner.x;
    for (std::size_t part = 0; part < 2; ++part)
      if (planes[part]) {
        float* o = planes[part]->ptr<float>(kept.y + y) + kept.x;
        for (int x = 0; x < kept.width; ++x) o[x] = r[2 * x + part];
      }
  }
}

const cv::Mat& GaborBank::kernel_spectrum(GaborSpectra& spectra, std::size_t k) const {
  cv::Mat& s = spectra.spectra[k];
  if (s.empty()) s = spectrum_of_kernel(k, *spectra.dft);
  return s;
}

void GaborBank::pad_greyscale(const Frame& frame, const cv::Rect& grown, const cv::Size& size,
                              cv::Mat& image, int threads) {
  image.create(size, CV_32FC2);
  parallel_ranges(
      static_cast<std::size_t>(size.height), threads, [&](std::size_t begin, std::size_t end) {
        for (int y = static_cast<int>(begin); y < static_cast<int>(end); ++y) {
          float* row = image.ptr<float>(y);
          std::fill(row, row + 2 * size.width, 0.0f);
          if (y >= grown.height) continue;
          const cv::Vec3b* in =
              frame.color.ptr<cv::Vec3b>(std::clamp(grown.y + y, 0, frame.rows() - 1));
          for (int x = 0; x < grown.width; ++x)
            row[2 * x] =
                static_cast<float>(grey_of(in[std::clamp(grown.x + x, 0, frame.cols() - 1)]));
        }
      });
}

GaborSpectra& GaborBank::spectra_for(PreparedFrame& out, const cv::Size& size) const {
  constexpr std::size_t kept_sizes = 4;
  auto& cache = out.gabor_spectra;
  for (std::size_t i = 0; i < cache.size(); ++i)
    if (cache[i].dft->size() == size && cache[i].half_size == parameters_.half_size) {
      std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(i),
                  cache.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      return cache.front();
    }
  if (cache.size() >= kept_sizes) cache.pop_back();
  cache.insert(cache.begin(),
               GaborSpectra{parameters_.half_size, std::make_shared<const ComplexDft>(size),
                            std::vector<cv::Mat>(kSize / 2)});
  return cache.front();
}

cv::Mat GaborBank::spectrum_of_kernel(std::size_t k, const ComplexDft& dft) const {
  const cv::Size size = dft.size();
  const cv::Mat re = kernel_part(2 * k), im = kernel_part(2 * k + 1);
  const int L = parameters_.half_size;
  cv::Mat wrapped = cv::Mat::zeros(size, CV_32FC2);
  for (int r = 0; r < re.rows; ++r)
    for (int c = 0; c < re.cols; ++c) {
      const int y = ((L - r) % size.height + size.height) % size.height;
      const int x = ((L - c) % size.width + size.width) % size.width;
      wrapped.at<cv::Vec2f>(y, x) = cv::Vec2f(static_cast<float>(re.at<double>(r, c)),
                                              static_cast<float>(im.at<double>(r, c)));
    }
  cv::Mat spectrum, scratch, real;
  dft.forward(wrapped, spectrum, scratch);
  cv::extractChannel(spectrum, real, 0);
  real *= 1.0 / (static_cast<double>(size.width) * size.height);
  return real;
}

}  // namespace handseg
