#include "features/complex_dft.hpp"

#include <algorithm>
#include <string>

#include "handseg/core/error.hpp"

#if HANDSEG_HAVE_FFTW
#include <fftw3.h>

#include <mutex>
#endif

namespace handseg {
namespace {

void check_argument(const cv::Mat& in, const cv::Mat& out, cv::Size size) {
  if (in.type() != CV_32FC2 || in.size() != size || !in.isContinuous())
    throw Error("ComplexDft: the input must be a continuous CV_32FC2 matrix of " +
                std::to_string(size.width) + " x " + std::to_string(size.height));
  if (!out.empty() && out.data == in.data)
    throw Error("ComplexDft: the output must not be the input");
}

}  // namespace

#if HANDSEG_HAVE_FFTW

namespace {

// n = 2^a 3^b 5^c, with min_twos <= a <= max_twos.
bool smooth(int n, int min_twos, int max_twos) {
  int twos = 0;
  for (; n % 2 == 0; n /= 2) ++twos;
  for (int p : {3, 5})
    while (n % p == 0) n /= p;
  return n == 1 && twos >= min_twos && twos <= max_twos;
}

}  // namespace

// Rows first (out of place), then columns (in place in `out`), each one FFTW "many" plan. FFTW's
// planner is not thread-safe, so planning and destroying take one lock; executing a plan on new
// arrays (fftwf_execute_dft) is thread-safe.
struct ComplexDft::Plans {
  fftwf_plan rows[2] = {nullptr, nullptr};  // forward, inverse
  fftwf_plan columns[2] = {nullptr, nullptr};

  static std::mutex& planner() {
    static std::mutex m;
    return m;
  }
  ~Plans() {
    std::lock_guard<std::mutex> lock(planner());
    for (fftwf_plan p : {rows[0], rows[1], columns[0], columns[1]})
      if (p) fftwf_destroy_plan(p);
  }
};

ComplexDft::ComplexDft(cv::Size size) : size_(size), plans_(std::make_unique<Plans>()) {
  if (size.width <= 0 || size.height <= 0) throw Error("ComplexDft: an empty transform size");
  const int cols = size.width, rows = size.height;
  const std::size_t n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  std::lock_guard<std::mutex> lock(Plans::planner());
  // FFTW_ESTIMATE neither reads nor writes the arrays; they only give the plans their alignment.
  auto* a = static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * n));
  auto* b = static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * n));
  for (int d = 0; d < 2; ++d) {
    const int sign = d == 0 ? FFTW_FORWARD : FFTW_BACKWARD;
    plans_->rows[d] = fftwf_plan_many_dft(1, &cols, rows, a, nullptr, 1, cols, b, nullptr, 1, cols,
                                          sign, FFTW_ESTIMATE);
    plans_->columns[d] = fftwf_plan_many_dft(1, &rows, cols, b, nullptr, cols, 1, b, nullptr, cols,
                                             1, sign, FFTW_ESTIMATE);
  }
  fftwf_free(a);
  fftwf_free(b);
  for (int d = 0; d < 2; ++d)
    if (!plans_->rows[d] || !plans_->columns[d])
      throw Error("ComplexDft: FFTW could not plan a " + std::to_string(cols) + " x " +
                  std::to_string(rows) + " transform");
}

void ComplexDft::run(bool inverse, const cv::Mat& in, cv::Mat& out) const {
  check_argument(in, out, size_);
  out.create(size_, CV_32FC2);
  auto* src = reinterpret_cast<fftwf_complex*>(
      const_cast<uchar*>(in.data));  // FFTW does not write an out-of-place input
  auto* dst = reinterpret_cast<fftwf_complex*>(out.data);
  // cv::Mat allocations are 64-byte aligned, as the planning arrays are; a plan may only run on
  // arrays aligned like those it was planned for.
  if (fftwf_alignment_of(reinterpret_cast<float*>(src)) != 0 ||
      fftwf_alignment_of(reinterpret_cast<float*>(dst)) != 0)
    throw Error("ComplexDft: the matrices must be 16-byte aligned");
  fftwf_execute_dft(plans_->rows[inverse], src, dst);
  fftwf_execute_dft(plans_->columns[inverse], dst, dst);
}

cv::Size ComplexDft::fast_size(cv::Size at_least) {
  // The column pass strides by a row; a width with a large power of two maps a column's
  // elements onto few cache sets (512 x 640 is several times slower than 512 x 720), so widths
  // keep at most 2^4 once past 64. Sides with few twos are slow too (FFTW's odd radices), so a
  // side past 64 takes the smallest size with at least 2^4, else 2^3, else any, that lies
  // within a quarter above the request (BM_InverseDft compares sizes).
  auto next = [](int n, int max_twos) {
    n = std::max(n, 1);
    auto first = [&](int min_twos) {
      int m = n;
      while (!smooth(m, min_twos, m > 64 ? max_twos : 30)) ++m;
      return m;
    };
    if (n <= 64) return first(0);
    for (int min_twos : {4, 3})
      if (const int m = first(min_twos); m <= n + n / 4) return m;
    return first(0);
  };
  return {next(at_least.width, 4), next(at_least.height, 30)};
}

const char* ComplexDft::backend() {
  return "fftw";
}

#else  // OpenCV's transform

struct ComplexDft::Plans {};

ComplexDft::ComplexDft(cv::Size size) : size_(size) {
  if (size.width <= 0 || size.height <= 0) throw Error("ComplexDft: an empty transform size");
}

void ComplexDft::run(bool inverse, const cv::Mat& in, cv::Mat& out) const {
  check_argument(in, out, size_);
  cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT | (inverse ? cv::DFT_INVERSE : 0));
}

cv::Size ComplexDft::fast_size(cv::Size at_least) {
  return {cv::getOptimalDFTSize(at_least.width), cv::getOptimalDFTSize(at_least.height)};
}

const char* ComplexDft::backend() {
  return "opencv";
}

#endif

ComplexDft::~ComplexDft() = default;

void ComplexDft::forward(const cv::Mat& in, cv::Mat& out) const {
  run(false, in, out);
}
void ComplexDft::inverse(const cv::Mat& in, cv::Mat& out) const {
  run(true, in, out);
}

}  // namespace handseg
