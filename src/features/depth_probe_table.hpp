#pragma once
// Depth features (3.19) of many pixels at once, equal to evaluate() bit for bit but without its
// per-probe division and rounding: a frame holds a few thousand distinct depths, so each probe's
// pixel shift round(u / d(x)) is computed once per distinct depth (by probe_shift itself) and
// read from a table; out-of-image and invalid probes read a copy of the depth with a one-pixel
// border in which both already hold the frame's maximum (§3.2.2), so a probe is clamp and load.
// values_of_row() computes a row's pixels with SIMD gathers where the CPU has them
// (src/features/depth_probe_table.cpp).

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/features/prepared_frame.hpp"
#include "core/simd_level.hpp"

namespace handseg {

class DepthProbeTable {
 public:
  /// Builds the table of `features` (all DepthDifference) for the valid-depth pixels of `area`
  /// of `frame`. Keeps its buffers from call to call.
  void prepare(const PreparedFrame& frame, const std::vector<FeatureDescriptor>& features,
               const cv::Rect& area, int threads) {
    if (frame.cols + 2 > std::numeric_limits<std::int16_t>::max() ||
        frame.rows + 2 > std::numeric_limits<std::int16_t>::max())
      detail::fail("depth features: a frame of ", frame.cols, "x", frame.rows,
                   " pixels is too large");
    for (std::size_t k = 0; k < features.size(); ++k)
      if (features[k].kind != FeatureDescriptor::Kind::DepthDifference)
        detail::fail("depth probe table: feature ", k, " is not a depth feature");
    cols_ = frame.cols;
    rows_ = frame.rows;
    stride_ = frame.cols + 2;
    feature_count_ = features.size();
    // One spare element: a SIMD gather reads 32 bits at the last depth.
    probes_.assign(static_cast<std::size_t>(stride_) * (frame.rows + 2) + 1, frame.max_depth);
    for (int y = 0; y < frame.rows; ++y) {
      const std::uint16_t* in = frame.depth.ptr<std::uint16_t>(y);
      std::uint16_t* out = probes_.data() + static_cast<std::size_t>(y + 1) * stride_ + 1;
      for (int x = 0; x < frame.cols; ++x) out[x] = is_valid_depth(in[x]) ? in[x] : frame.max_depth;
    }
    // One row of shifts per distinct valid depth. Rows are kept from call to call while the
    // features and the frame's size stay (a camera's frames share most of their depths, and a
    // row depends on nothing else), so a frame computes only the rows of depths new to it.
    const int limit = std::max(frame.cols, frame.rows) + 1;
    if (!same_features(features) || limit != limit_) {
      offsets_.clear();
      for (const FeatureDescriptor& f : features)
        offsets_.push_back({f.u[0], f.u[1], f.v[0], f.v[1]});
      limit_ = limit;
      row_of_.clear();
      depths_.clear();
    }
    if (row_of_.size() < std::size_t{frame.max_depth} + 1)
      row_of_.resize(std::size_t{frame.max_depth} + 1, kNoRow);
    const std::size_t known = depths_.size();
    for (int y = area.y; y < area.y + area.height; ++y) {
      const std::uint16_t* in = frame.depth.ptr<std::uint16_t>(y);
      for (int x = area.x; x < area.x + area.width; ++x)
        if (is_valid_depth(in[x]) && row_of_[in[x]] == kNoRow) {
          row_of_[in[x]] = static_cast<std::uint32_t>(depths_.size());
          depths_.push_back(in[x]);
        }
    }
    if (depths_.size() * feature_count_ * 2 >= std::size_t{1} << 31) {
      offsets_.clear();  // the new depths have no rows: the next call starts the table again
      detail::fail("depth probe table: ", depths_.size(), " depths x ", feature_count_,
                   " features do not fit");
    }
    shifts_.resize(depths_.size() * feature_count_ * 2);
    // A shift beyond the frame's size lands outside it either way; clamped, it fits 16 bits.
    auto shift = [limit](const float* offset,
                         std::uint16_t d) {  // dx in the low, dy in the high 16 bits
      const auto dx =
          static_cast<std::uint16_t>(std::clamp(probe_shift(offset[0], d), -limit, limit));
      const auto dy =
          static_cast<std::uint16_t>(std::clamp(probe_shift(offset[1], d), -limit, limit));
      return static_cast<std::int32_t>(std::uint32_t{dx} | (std::uint32_t{dy} << 16));
    };
    parallel_for(depths_.size() - known, threads, [&](std::size_t i) {
      std::int32_t* row = shifts_.data() + (known + i) * feature_count_ * 2;
      for (std::size_t k = 0; k < feature_count_; ++k) {
        row[2 * k + 0] = shift(features[k].u, depths_[known + i]);
        row[2 * k + 1] = shift(features[k].v, depths_[known + i]);
      }
    });
    // A probe whose shift is zero at every depth of the table (those of the area among them)
    // reads the pixel itself.
    if (known == 0) own_.assign(feature_count_, 3);
    for (std::size_t r = known; r < depths_.size(); ++r) {
      const std::int32_t* row = shifts_.data() + r * feature_count_ * 2;
      for (std::size_t k = 0; k < feature_count_; ++k)
        own_[k] &= static_cast<std::uint8_t>((row[2 * k] == 0 ? 1u : 0u) |
                                             (row[2 * k + 1] == 0 ? 2u : 0u));
    }
  }

  /// Which SIMD kernel values_of_row() uses (the widest this CPU runs unless chosen, for tests).
  detail::SimdLevel simd() const { return simd_; }
  void select_simd(detail::SimdLevel kernel) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level()))
      detail::fail("depth probe table: this CPU cannot run the requested SIMD kernel");
    simd_ = kernel;
  }

  /// Every feature k at the n pixels (xs[i], y) of one row of the prepared area, all of valid
  /// depth (depth_row is that row of the frame's depth): out[out_rows[k] * out_stride + i] =
  /// value(k, xs[i], y, ...). Thread-safe.
  void values_of_row(const std::int32_t* xs, std::size_t n, int y, const std::uint16_t* depth_row,
                     const std::uint16_t* out_rows, float* out, std::size_t out_stride) const;

  /// The depths the table has rows of: those of every area prepared since the features or the
  /// frame's size last changed.
  std::size_t distinct_depths() const { return depths_.size(); }

  /// The shifts of `d`, the valid depth of a pixel of the prepared area: pass to value().
  const std::int32_t* shifts_of(std::uint16_t d) const {
    return shifts_.data() + row_of_[d] * feature_count_ * 2;
  }

  /// Feature k (its index in prepare()'s list) at pixel (x, y) whose depth's shifts are `shifts`.
  float value(std::size_t k, int x, int y, const std::int32_t* shifts) const {
    return static_cast<float>(int{probe(x, y, shifts[2 * k])} -
                              int{probe(x, y, shifts[2 * k + 1])});
  }

 private:
  static constexpr std::uint32_t kNoRow = std::numeric_limits<std::uint32_t>::max();

  // Whether `features` have the offsets the rows were computed for.
  bool same_features(const std::vector<FeatureDescriptor>& features) const {
    if (features.size() != offsets_.size()) return false;
    for (std::size_t k = 0; k < features.size(); ++k) {
      const FeatureDescriptor& f = features[k];
      if (offsets_[k] != std::array<float, 4>{f.u[0], f.u[1], f.v[0], f.v[1]}) return false;
    }
    return true;
  }

  // The depth a probe of pixel (x, y) with shift `packed` reads.
  std::uint16_t probe(int x, int y, std::int32_t packed) const {
    const auto word = static_cast<std::uint32_t>(packed);
    x = std::clamp(x + static_cast<std::int16_t>(word & 0xffffu), -1, cols_);
    y = std::clamp(y + static_cast<std::int16_t>(word >> 16), -1, rows_);
    return probes_[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(stride_) +
                   static_cast<std::size_t>(x + 1)];
  }

  int cols_ = 0, rows_ = 0, stride_ = 0;
  std::size_t feature_count_ = 0;
  std::vector<std::uint16_t> probes_;          // depth, invalid and a one-pixel border = max depth
  std::vector<std::array<float, 4>> offsets_;  // per feature: the u and v the rows are of
  int limit_ = 0;                              // and the clamp of their shifts
  std::vector<std::uint32_t> row_of_;          // depth in mm -> row of shifts_
  std::vector<std::uint16_t> depths_;          // row -> depth
  std::vector<std::int32_t> shifts_;  // row-major: per feature u then v, each dx | dy << 16
  std::vector<std::uint8_t> own_;     // per feature: bit 0 (u), bit 1 (v): shift 0 at every depth
  detail::SimdLevel simd_ = detail::best_simd_level();
};

}  // namespace handseg
