#pragma once
// The per-frame planes that features read: color-space channels, Gabor responses, depth.
// Only the planes the chosen features need are computed (never 229 planes per frame).

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

class ComplexDft;  // the Gabor bank's transform (src/features/complex_dft.hpp)

/// Float planes of a prepared frame, by id. Three per color space, then 48 Gabor responses in
/// the feature order of (3.17): scale, orientation, (Re, Im); then the planes of extractors
/// written outside the library (features/extractor.hpp), up to `capacity` planes in all.
namespace plane {
constexpr std::uint16_t rgb = 0;
constexpr std::uint16_t hsv = 3;
constexpr std::uint16_t lab = 6;
constexpr std::uint16_t gabor = 9;
constexpr std::uint16_t count = gabor + 48;  // the built-in planes
constexpr std::uint16_t capacity = 512;
}  // namespace plane

using PlaneMask = std::bitset<plane::capacity>;

/// What a feature reads at a pixel. Plain data, so that one evaluation routine serves both
/// training extraction and lazy evaluation during tree traversal (docs/features.md, "One code
/// path").
struct FeatureDescriptor {
  enum class Kind : std::uint8_t { PlaneSample, DepthDifference };
  Kind kind = Kind::PlaneSample;
  std::uint16_t plane = 0;  // PlaneSample: which float plane
  std::int8_t dx = 0;       // PlaneSample: column offset, border replicated
  std::int8_t dy = 0;       // PlaneSample: row offset
  float u[2] = {0.f, 0.f};  // DepthDifference: (column, row) offset in pixel*metre (3.19)
  float v[2] = {0.f, 0.f};
};

/// The Gabor kernels' spectra for transforms of one size, and that size's transform.
struct GaborSpectra {
  int half_size = -1;
  std::shared_ptr<const ComplexDft> dft;  // its size is the transforms' size
  std::vector<cv::Mat> spectra;  // per (scale, orientation), times 1/N; empty until first needed
};

/// Pixels around every plane: a plane sample's neighbour outside the frame lies in this border,
/// which replicates the frame's edge (fill_plane_borders), so the traversal reads it without a
/// clamp. The 3x3 color patches reach one pixel.
constexpr int kPlaneBorder = 1;

/// A frame's planes. Reusable: `prepare` keeps the buffers of an earlier frame of the same size.
struct PreparedFrame {
  // By plane id: CV_32F, frame size; empty when not prepared. Built-in planes first, an
  // extractor's own planes after them (create_plane makes room).
  std::vector<cv::Mat> planes = std::vector<cv::Mat>(plane::count);
  std::vector<cv::Mat> bordered = std::vector<cv::Mat>(
      plane::count);  // each plane's buffer, kPlaneBorder pixels wider on every side
  PlaneMask ready;
  cv::Rect area;                // where the planes hold values (the whole frame unless asked less)
  cv::Mat depth;                // CV_16U millimetres (shares the frame's data)
  std::uint16_t max_depth = 0;  // read by out-of-image and invalid probes (§3.2.2)
  int rows = 0;
  int cols = 0;
  // The Gabor kernels' spectra of the last few transform sizes (GaborBank::prepare).
  std::vector<GaborSpectra> gabor_spectra;
  // Per worker: a product, its transform, and the transform's scratch.
  std::vector<std::array<cv::Mat, 3>> gabor_scratch;
  cv::Mat gabor_image, gabor_spectrum;  // the padded greyscale image and its transform
  // The responses at some pixels only (GaborBank::prepare_grid, prepare_where): the folded
  // grid's transform, the kernel spectra of the strips' sizes, and per worker the buffers on
  // which a strip's or a fold's matrices lie.
  std::shared_ptr<const ComplexDft> gabor_grid_dft;
  std::vector<GaborSpectra> gabor_strip_spectra;
  std::vector<std::array<cv::Mat, 5>> gabor_pixel_scratch;
  // The colors the planes were computed from: the frame's, balanced and smoothed where the
  // features ask it (sharing the frame's data where they do not).
  cv::Mat color;

  bool depth_valid(int x, int y) const { return is_valid_depth(depth.at<std::uint16_t>(y, x)); }
};

/// Makes plane `id` of `out` a CV_32F plane of `size` inside a buffer with kPlaneBorder pixels
/// around it, keeping the buffer of an earlier frame of the same size.
inline cv::Mat& create_plane(PreparedFrame& out, std::uint16_t id, const cv::Size& size) {
  if (id >= out.planes.size()) {
    out.planes.resize(std::size_t{id} + 1);
    out.bordered.resize(std::size_t{id} + 1);
  }
  out.bordered[id].create(size.height + 2 * kPlaneBorder, size.width + 2 * kPlaneBorder, CV_32F);
  out.planes[id] = out.bordered[id](cv::Rect(kPlaneBorder, kPlaneBorder, size.width, size.height));
  return out.planes[id];
}

/// Fills the border of every ready plane next to where `out.area` meets the frame's edge with
/// the nearest pixel of the area (cv::BORDER_REPLICATE), as evaluate()'s clamp reads it.
inline void fill_plane_borders(PreparedFrame& out) {
  const cv::Rect a = out.area;
  if (a.empty()) return;
  constexpr int b = kPlaneBorder;
  for (std::size_t id = 0; id < out.planes.size(); ++id) {
    if (!out.ready[id]) continue;
    cv::Mat& buffer = out.bordered[id];  // pixel (x, y) of the plane is (x + b, y + b) here
    const int cols = buffer.cols - 2 * b, rows = buffer.rows - 2 * b;
    // The columns to fill, and the area's columns, in the buffer's coordinates.
    const int left = a.x + b, right = a.br().x + b;  // [left, right)
    const int first = a.x == 0 ? 0 : left, end = a.br().x == cols ? cols + 2 * b : right;
    for (int y = a.y + b; y < a.br().y + b; ++y) {
      float* row = buffer.ptr<float>(y);
      std::fill(row + first, row + left, row[left]);
      std::fill(row + right, row + end, row[right - 1]);
    }
    auto copy_row = [&](int from, int to) {
      std::copy(buffer.ptr<float>(from) + first, buffer.ptr<float>(from) + end,
                buffer.ptr<float>(to) + first);
    };
    if (a.y == 0)
      for (int y = 0; y < b; ++y) copy_row(b, y);
    if (a.br().y == rows)
      for (int y = rows + b; y < rows + 2 * b; ++y) copy_row(rows + b - 1, y);
  }
}

/// The pixels an extractor computes: `area` within the frame (empty when they do not meet), or
/// the whole frame. Any rectangle is taken, in 64 bits: cv::Rect's own intersection overflows for
/// one reaching past INT_MAX.
inline cv::Rect area_to_prepare(const Frame& frame, const std::optional<cv::Rect>& area) {
  if (!area) return cv::Rect(0, 0, frame.cols(), frame.rows());
  if (area->width <= 0 || area->height <= 0) return cv::Rect();
  const long long x0 = std::max<long long>(area->x, 0), y0 = std::max<long long>(area->y, 0);
  const long long x1 =
      std::min<long long>(static_cast<long long>(area->x) + area->width, frame.cols());
  const long long y1 =
      std::min<long long>(static_cast<long long>(area->y) + area->height, frame.rows());
  if (x1 <= x0 || y1 <= y0) return cv::Rect();
  return cv::Rect(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
                  static_cast<int>(y1 - y0));
}

/// Depth read by a probe: the frame's maximum where the probe is outside or invalid (§3.2.2).
inline std::uint16_t probe_depth(const PreparedFrame& frame, int x, int y) {
  if (x < 0 || y < 0 || x >= frame.cols || y >= frame.rows) return frame.max_depth;
  const std::uint16_t d = frame.depth.ptr<std::uint16_t>(y)[x];
  return is_valid_depth(d) ? d : frame.max_depth;
}

/// Pixel shift of an offset in pixel*metre at depth `depth_mm`: round(u / d(x)) with d(x) in
/// metres (3.19), rounding half away from zero.
inline int probe_shift(float offset, std::uint16_t depth_mm) {
  // Equal to std::lround of the quotient for every value it can take (|q| < 2^31), but inline:
  // the library call was a tenth of the time of a whole frame's votes. The cast truncates toward
  // zero and q - t is exact, so the half-way test is exact too.
  const double q = static_cast<double>(offset) / (depth_mm / 1000.0);
  const int t = static_cast<int>(q);
  const double fraction = q - t;
  return t + (fraction >= 0.5) - (fraction <= -0.5);
}

/// The value of one feature at pixel (x, y) = (column, row). A depth feature of a pixel whose own
/// depth is invalid is undefined (§3.3.1): it reads NaN, never a training sample.
inline float evaluate(const PreparedFrame& frame, const FeatureDescriptor& feature, int x, int y) {
  if (feature.kind == FeatureDescriptor::Kind::PlaneSample) {
    const int xx = std::min(std::max(x + feature.dx, 0), frame.cols - 1);
    const int yy = std::min(std::max(y + feature.dy, 0), frame.rows - 1);
    return frame.planes[feature.plane].ptr<float>(yy)[xx];
  }
  const std::uint16_t d = frame.depth.ptr<std::uint16_t>(y)[x];
  if (!is_valid_depth(d)) return std::numeric_limits<float>::quiet_NaN();
  const int first =
      probe_depth(frame, x + probe_shift(feature.u[0], d), y + probe_shift(feature.u[1], d));
  const int second =
      probe_depth(frame, x + probe_shift(feature.v[0], d), y + probe_shift(feature.v[1], d));
  return static_cast<float>(first - second);
}

}  // namespace handseg
