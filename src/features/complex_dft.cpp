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

void check_input(const cv::Mat& in, cv::Size size, const char* what) {
  if (in.type() != CV_32FC2 || in.size() != size || !in.isContinuous())
    throw Error(std::string("ComplexDft: the ") + what +
                " must be a continuous CV_32FC2 matrix of " + std::to_string(size.width) + " x " +
                std::to_string(size.height));
}

void check_outputs(const cv::Mat& in, const cv::Mat& out, const cv::Mat& scratch) {
  for (const cv::Mat* m : {&out, &scratch})
    if (!m->empty() && m->data == in.data)
      throw Error("ComplexDft: the output and the scratch must not be the input");
  if (!out.empty() && out.data == scratch.data)
    throw Error("ComplexDft: the output must not be the scratch");
}

}  // namespace

#if HANDSEG_HAVE_FFTW

namespace {

// n = 2^a 3^b 5^c.
bool smooth(int n) {
  for (int p : {2, 3, 5})
    while (n % p == 0) n /= p;
  return n == 1;
}

// A side that FFTW_ESTIMATE's plans transform fast past 64 (BM_InverseDft, docs/features.md):
// 2^a, 3 2^a or 5 2^a, and three sizes measured fast with a second odd factor (a 640x480
// frame's 670 columns take 672, 0.7x the time of 720 = 2^4 3^2 5; 224 = 2^5 7 took 1.7x the
// time of 240).
bool fast_side(int n) {
  if (n == 240 || n == 672 || n == 1344) return true;
  while (n % 2 == 0) n /= 2;
  return n == 1 || n == 3 || n == 5;
}

}  // namespace

// Four FFTW "many" plans of contiguous rows: the forward transform's rows (out of place, into
// the scratch) and its columns (in place in the transposed spectrum), the inverse's columns
// (out of place, into the scratch) and rows (in place in the output). FFTW's planner is not
// thread-safe, so planning and destroying take one lock; executing a plan on new arrays
// (fftwf_execute_dft) is thread-safe.
struct ComplexDft::Plans {
  fftwf_plan forward_rows = nullptr, forward_columns = nullptr;
  fftwf_plan inverse_columns = nullptr, inverse_rows = nullptr;

  static std::mutex& planner() {
    static std::mutex m;
    return m;
  }
  ~Plans() {
    std::lock_guard<std::mutex> lock(planner());
    for (fftwf_plan p : {forward_rows, forward_columns, inverse_columns, inverse_rows})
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
  // `count` transforms of `length` contiguous elements each.
  auto many = [](int length, int count, fftwf_complex* in, fftwf_complex* out, int sign) {
    return fftwf_plan_many_dft(1, &length, count, in, nullptr, 1, length, out, nullptr, 1, length,
                               sign, FFTW_ESTIMATE);
  };
  plans_->forward_rows = many(cols, rows, a, b, FFTW_FORWARD);
  plans_->forward_columns = many(rows, cols, b, b, FFTW_FORWARD);
  plans_->inverse_columns = many(rows, cols, a, b, FFTW_BACKWARD);
  plans_->inverse_rows = many(cols, rows, b, b, FFTW_BACKWARD);
  fftwf_free(a);
  fftwf_free(b);
  for (fftwf_plan p : {plans_->forward_rows, plans_->forward_columns, plans_->inverse_columns,
                       plans_->inverse_rows})
    if (!p)
      throw Error("ComplexDft: FFTW could not plan a " + std::to_string(cols) + " x " +
                  std::to_string(rows) + " transform");
}

namespace {

fftwf_complex* complex_data(const cv::Mat& m) {
  auto* data = reinterpret_cast<fftwf_complex*>(m.data);  // FFTW does not write an input
  // cv::Mat allocations are 64-byte aligned, as the planning arrays are; a plan may only run on
  // arrays aligned like those it was planned for.
  if (fftwf_alignment_of(reinterpret_cast<float*>(data)) != 0)
    throw Error("ComplexDft: the matrices must be 16-byte aligned");
  return data;
}

}  // namespace

void ComplexDft::forward(const cv::Mat& in, cv::Mat& spectrum, cv::Mat& scratch) const {
  check_input(in, size_, "input");
  check_outputs(in, spectrum, scratch);
  scratch.create(size_, CV_32FC2);
  fftwf_execute_dft(plans_->forward_rows, complex_data(in), complex_data(scratch));
  cv::transpose(scratch, spectrum);
  fftwf_execute_dft(plans_->forward_columns, complex_data(spectrum), complex_data(spectrum));
}

void ComplexDft::inverse(const cv::Mat& spectrum, cv::Mat& out, cv::Mat& scratch) const {
  check_input(spectrum, spectrum_size(), "spectrum");
  check_outputs(spectrum, out, scratch);
  scratch.create(spectrum_size(), CV_32FC2);
  fftwf_execute_dft(plans_->inverse_columns, complex_data(spectrum), complex_data(scratch));
  cv::transpose(scratch, out);
  fftwf_execute_dft(plans_->inverse_rows, complex_data(out), complex_data(out));
}

cv::Size ComplexDft::fast_size(cv::Size at_least) {
  // Up to 64 any 2^a 3^b 5^c; past it the next fast side, at most a third above the request.
  auto next = [](int n) {
    n = std::max(n, 1);
    while (!(n <= 64 ? smooth(n) : fast_side(n))) ++n;
    return n;
  };
  return {next(at_least.width), next(at_least.height)};
}

const char* ComplexDft::backend() {
  return "fftw";
}

#else  // OpenCV's transform

struct ComplexDft::Plans {};

ComplexDft::ComplexDft(cv::Size size) : size_(size) {
  if (size.width <= 0 || size.height <= 0) throw Error("ComplexDft: an empty transform size");
}

void ComplexDft::forward(const cv::Mat& in, cv::Mat& spectrum, cv::Mat& scratch) const {
  check_input(in, size_, "input");
  check_outputs(in, spectrum, scratch);
  cv::dft(in, scratch, cv::DFT_COMPLEX_OUTPUT);
  cv::transpose(scratch, spectrum);
}

void ComplexDft::inverse(const cv::Mat& spectrum, cv::Mat& out, cv::Mat& scratch) const {
  check_input(spectrum, spectrum_size(), "spectrum");
  check_outputs(spectrum, out, scratch);
  cv::transpose(spectrum, scratch);
  cv::dft(scratch, out, cv::DFT_COMPLEX_OUTPUT | cv::DFT_INVERSE);
}

cv::Size ComplexDft::fast_size(cv::Size at_least) {
  return {cv::getOptimalDFTSize(at_least.width), cv::getOptimalDFTSize(at_least.height)};
}

const char* ComplexDft::backend() {
  return "opencv";
}

#endif

ComplexDft::~ComplexDft() = default;

}  // namespace handseg
