// GaborBank's responses at some pixels only, for the coarse-to-fine mask (docs/features.md):
// a grid's, from the whole frame's spectrum folded onto the grid; undecided pixels', from
// transforms of strips around them.

#include <algorithm>
#include <atomic>

#include "features/complex_dft.hpp"
#include "features/spectrum_product.hpp"
#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/features/gabor_bank.hpp"

namespace handseg {
namespace {

// A continuous matrix of `size` and `type` on `buffer`'s memory, which grows when it is too
// small: the strips' transforms have many sizes, and reallocating per strip would cost more
// than the small transforms do.
cv::Mat view(cv::Mat& buffer, cv::Size size, int type) {
  const std::size_t bytes = static_cast<std::size_t>(size.area()) * CV_ELEM_SIZE(type);
  if (buffer.total() < bytes) buffer.create(1, static_cast<int>(bytes), CV_8U);
  return cv::Mat(size, type, buffer.data);
}

// The smallest fast transform size at least `at_least` whose sides are multiples of `step`, or
// an empty size where none is near.
cv::Size fast_multiple(cv::Size at_least, int step) {
  auto side = [step](int n) {
    for (int tries = 0; tries < 64; ++tries) {
      const int m = ComplexDft::fast_size(cv::Size(n, 1)).width;
      if (m % step == 0) return m;
      n = m + 1;
    }
    return 0;
  };
  const int w = side(at_least.width), h = side(at_least.height);
  return w > 0 && h > 0 ? cv::Size(w, h) : cv::Size();
}

// folded += the product of `spectrum` and the kernel's real spectrum `kernel`, summed over the
// aliases of each entry on a grid `step` times coarser: entry (kx, ky) lands on
// (kx mod W/step, ky mod H/step). In the transposed layout (complex_dft.hpp) a spectrum row kx
// is `step` runs of H/step entries, each added onto folded row kx mod W/step.
void fold_product(const cv::Mat& spectrum, const cv::Mat& kernel, int step, cv::Mat& folded) {
  const int run = folded.cols;
  for (int kx = 0; kx < spectrum.rows; ++kx) {
    const float* s = spectrum.ptr<float>(kx);
    const float* k = kernel.ptr<float>(kx);
    float* f = folded.ptr<float>(kx % folded.rows);
    for (int q = 0; q < step; ++q, s += 2 * run, k += run)
      for (int c = 0; c < run; ++c) {
        f[2 * c] += s[2 * c] * k[c];
        f[2 * c + 1] += s[2 * c + 1] * k[c];
      }
  }
}

}  // namespace

bool GaborBank::prepare_grid(const Frame& frame, const PlaneMask& needed, PreparedFrame& out,
                             int threads, const cv::Rect& area, int step) const {
  if (step < 1) detail::fail("GaborBank: a grid step of ", step, "; give 1 or more");
  const std::vector<std::size_t> pairs = needed_pairs(needed);
  const cv::Rect kept = area & cv::Rect(0, 0, frame.cols(), frame.rows());
  if (pairs.empty() || kept.empty()) return true;
  const int L = parameters_.half_size;
  // The padding before the area is a multiple of the step, so that the grid's pixels are the
  // folded transform's samples; after it, L pixels keep the circular convolution linear.
  const int before = (L + step - 1) / step * step;
  const cv::Rect grown(kept.x - before, kept.y - before, kept.width + before + L,
                       kept.height + before + L);
  const cv::Size size = fast_multiple(grown.size(), step);
  if (size.empty()) return false;
  GaborSpectra& cached = spectra_for(out, size);
  const cv::Size coarse(size.width / step, size.height / step);
  if (!out.gabor_grid_dft || out.gabor_grid_dft->size() != coarse)
    out.gabor_grid_dft = std::make_shared<const ComplexDft>(coarse);
  const ComplexDft& small = *out.gabor_grid_dft;
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), pairs.size());
  if (out.gabor_scratch.size() < 1) out.gabor_scratch.resize(1);
  if (out.gabor_pixel_scratch.size() < workers) out.gabor_pixel_scratch.resize(workers);
  pad_greyscale(frame, grown, size, out.gabor_image, threads);
  const cv::Mat& spectrum = out.gabor_spectrum;
  cached.dft->forward(out.gabor_image, out.gabor_spectrum, out.gabor_scratch[0][2]);
  std::vector<std::array<cv::Mat*, 2>> planes(pairs.size());
  for (std::size_t w = 0; w < pairs.size(); ++w)
    planes[w] = planes_of_pair(pairs[w], needed, out, frame.color.size());
  const int first = before / step;  // the area's corner on the coarse grid
  parallel_for(workers, threads, [&](std::size_t worker) {
    std::array<cv::Mat, 5>& buffers = out.gabor_pixel_scratch[worker];
    cv::Mat folded = view(buffers[0], small.spectrum_size(), CV_32FC2);
    cv::Mat response = view(buffers[1], coarse, CV_32FC2);
    cv::Mat scratch = view(buffers[2], small.spectrum_size(), CV_32FC2);
    for (std::size_t w = worker; w < pairs.size(); w += workers) {
      folded.setTo(0);
      fold_product(spectrum, kernel_spectrum(cached, pairs[w]), step, folded);
      small.inverse(folded, response, scratch);  // the 1/N of the whole size is in the kernel's
      for (int y = kept.y, j = first; y < kept.br().y; y += step, ++j) {
        const float* r = response.ptr<float>(j);
        for (std::size_t part = 0; part < 2; ++part) {
          if (!planes[w][part]) continue;
          float* o = planes[w][part]->ptr<float>(y);
          for (int x = kept.x, i = first; x < kept.br().x; x += step, ++i) o[x] = r[2 * i + part];
        }
      }
    }
  });
  return true;
}

void GaborBank::prepare_where(const Frame& frame, const PlaneMask& needed, PreparedFrame& out,
                              int threads, const cv::Mat& where, const cv::Rect& area) const {
  if (where.type() != CV_8UC1 || where.size() != frame.color.size())
    detail::fail("GaborBank: the pixels to compute must be a CV_8U mask of the frame's size");
  const std::vector<std::size_t> pairs = needed_pairs(needed);
  const cv::Rect kept = area & cv::Rect(0, 0, frame.cols(), frame.rows());
  if (pairs.empty() || kept.empty()) return;
  const int L = parameters_.half_size;
  // Bands of rows a fast transform of 32 rows or more holds with the kernel's reach; in each,
  // the runs of columns that hold a wanted pixel, merged across gaps narrower than 2L (two
  // strips would transform the gap's 2L columns twice).
  const int band_rows = ComplexDft::fast_size(cv::Size(1, 2 * L + 32)).height;
  const int band = band_rows - 2 * L;
  struct Strip {
    cv::Rect kept;
    GaborSpectra* spectra;
  };
  std::vector<Strip> strips;
  std::vector<cv::Size> sizes;
  std::vector<std::uint8_t> wanted(static_cast<std::size_t>(kept.width));
  for (int y0 = kept.y; y0 < kept.br().y; y0 += band) {
    const int y1 = std::min(y0 + band, kept.br().y);
    std::fill(wanted.begin(), wanted.end(), 0);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* m = where.ptr<std::uint8_t>(y) + kept.x;
      for (int x = 0; x < kept.width; ++x) wanted[x] |= m[x];
    }
    for (int x = 0; x < kept.width;) {
      if (!wanted[x]) {
        ++x;
        continue;
      }
      int end = x + 1;
      for (int c = x + 1; c < kept.width && c - end < 2 * L; ++c)
        if (wanted[c]) end = c + 1;
      strips.push_back({cv::Rect(kept.x + x, y0, end - x, y1 - y0), nullptr});
      sizes.push_back(ComplexDft::fast_size(cv::Size(end - x + 2 * L, band_rows)));
      x = end;
    }
  }
  if (strips.empty()) return;
  // Each size's kernel spectra before the strips run in parallel (they are kept for the next
  // frames; the widths of fast sizes are few).
  std::vector<GaborSpectra>& cache = out.gabor_strip_spectra;
  auto cached = [&](cv::Size size) {
    return std::find_if(cache.begin(), cache.end(), [&](const GaborSpectra& s) {
      return s.dft->size() == size && s.half_size == L;
    });
  };
  std::vector<cv::Size> new_sizes;
  for (const cv::Size& size : sizes)
    if (cached(size) == cache.end() &&
        std::find(new_sizes.begin(), new_sizes.end(), size) == new_sizes.end())
      new_sizes.push_back(size);
  constexpr std::size_t kept_sizes = 64;
  if (cache.size() + new_sizes.size() > kept_sizes) {
    cache.clear();
    new_sizes.clear();
    for (const cv::Size& size : sizes)
      if (std::find(new_sizes.begin(), new_sizes.end(), size) == new_sizes.end())
        new_sizes.push_back(size);
  }
  for (const cv::Size& size : new_sizes)
    cache.push_back(
        GaborSpectra{L, std::make_shared<const ComplexDft>(size), std::vector<cv::Mat>(kSize / 2)});
  for (std::size_t i = 0; i < strips.size(); ++i) strips[i].spectra = &*cached(sizes[i]);
  // The kernel spectra these strips' sizes still lack, each computed once.
  std::vector<std::pair<GaborSpectra*, std::size_t>> missing;
  for (const Strip& strip : strips)
    for (std::size_t k : pairs)
      if (strip.spectra->spectra[k].empty() &&
          std::find(missing.begin(), missing.end(), std::make_pair(strip.spectra, k)) ==
              missing.end())
        missing.emplace_back(strip.spectra, k);
  parallel_for(missing.size(), threads,
               [&](std::size_t i) { kernel_spectrum(*missing[i].first, missing[i].second); });
  // The widest strips first, dealt to whichever worker is free.
  std::sort(strips.begin(), strips.end(),
            [](const Strip& a, const Strip& b) { return a.kept.area() > b.kept.area(); });
  std::vector<std::array<cv::Mat*, 2>> planes(pairs.size());
  for (std::size_t w = 0; w < pairs.size(); ++w)
    planes[w] = planes_of_pair(pairs[w], needed, out, frame.color.size());
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), strips.size());
  if (out.gabor_pixel_scratch.size() < workers) out.gabor_pixel_scratch.resize(workers);
  std::atomic<std::size_t> next{0};
  parallel_for(workers, threads, [&](std::size_t worker) {
    std::array<cv::Mat, 5>& buffers = out.gabor_pixel_scratch[worker];
    for (std::size_t i; (i = next.fetch_add(1)) < strips.size();) {
      const Strip& strip = strips[i];
      const ComplexDft& dft = *strip.spectra->dft;
      const cv::Size size = dft.size(), transposed = dft.spectrum_size();
      const cv::Rect grown(strip.kept.x - L, strip.kept.y - L, strip.kept.width + 2 * L,
                           strip.kept.height + 2 * L);
      cv::Mat image = view(buffers[0], size, CV_32FC2);
      cv::Mat spectrum = view(buffers[1], transposed, CV_32FC2);
      cv::Mat product = view(buffers[2], transposed, CV_32FC2);
      cv::Mat response = view(buffers[3], size, CV_32FC2);
      pad_greyscale(frame, grown, size, image, 1);
      cv::Mat forward_scratch = view(buffers[4], size, CV_32FC2);
      dft.forward(image, spectrum, forward_scratch);
      cv::Mat inverse_scratch = view(buffers[4], transposed, CV_32FC2);
      for (std::size_t w = 0; w < pairs.size(); ++w) {
        multiply_by_real_spectrum(spectrum, strip.spectra->spectra[pairs[w]], product);
        dft.inverse(product, response, inverse_scratch);
        write_responses(response, cv::Point(L, L), strip.kept, planes[w]);
      }
    }
  });
}

}  // namespace handseg
