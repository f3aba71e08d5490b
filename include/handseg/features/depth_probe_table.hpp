#pragma once
// Depth features (3.19) of many pixels at once, equal to evaluate() bit for bit but without its
// per-probe division and rounding: a frame holds a few thousand distinct depths, so each probe's
// pixel shift round(u / d(x)) is computed once per distinct depth (by probe_shift itself) and
// read from a table; out-of-image and invalid probes read a copy of the depth with a one-pixel
// border in which both already hold the frame's maximum (§3.2.2), so a probe is clamp and load.

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

class DepthProbeTable {
 public:
  /// Builds the table of `features` (all DepthDifference) for the valid-depth pixels of `area`
  /// of `frame`. Keeps its buffers from call to call.
  void prepare(const PreparedFrame& frame, const std::vector<FeatureDescriptor>& features, const cv::Rect& area,
               int threads) {
    if (frame.cols + 2 > std::numeric_limits<std::int16_t>::max() ||
        frame.rows + 2 > std::numeric_limits<std::int16_t>::max())
      detail::fail("depth features: a frame of ", frame.cols, "x", frame.rows, " pixels is too large");
    for (std::size_t k = 0; k < features.size(); ++k)
      if (features[k].kind != FeatureDescriptor::Kind::DepthDifference)
        detail::fail("depth probe table: feature ", k, " is not a depth feature");
    cols_ = frame.cols;
    rows_ = frame.rows;
    stride_ = frame.cols + 2;
    feature_count_ = features.size();
    probes_.assign(static_cast<std::size_t>(stride_) * (frame.rows + 2), frame.max_depth);
    for (int y = 0; y < frame.rows; ++y) {
      const std::uint16_t* in = frame.depth.ptr<std::uint16_t>(y);
      std::uint16_t* out = probes_.data() + static_cast<std::size_t>(y + 1) * stride_ + 1;
      for (int x = 0; x < frame.cols; ++x) out[x] = is_valid_depth(in[x]) ? in[x] : frame.max_depth;
    }
    // One row of shifts per distinct valid depth of the area.
    row_of_.assign(std::size_t{frame.max_depth} + 1, kNoRow);
    depths_.clear();
    for (int y = area.y; y < area.y + area.height; ++y) {
      const std::uint16_t* in = frame.depth.ptr<std::uint16_t>(y);
      for (int x = area.x; x < area.x + area.width; ++x)
        if (is_valid_depth(in[x]) && row_of_[in[x]] == kNoRow) {
          row_of_[in[x]] = static_cast<std::uint32_t>(depths_.size());
          depths_.push_back(in[x]);
        }
    }
    shifts_.resize(depths_.size() * feature_count_ * 4);
    // A shift beyond the frame's size lands outside it either way; clamped, it fits 16 bits.
    const int limit = std::max(frame.cols, frame.rows) + 1;
    auto shift = [limit](float offset, std::uint16_t d) {
      return static_cast<std::int16_t>(std::clamp(probe_shift(offset, d), -limit, limit));
    };
    parallel_for(depths_.size(), threads, [&](std::size_t r) {
      std::int16_t* row = shifts_.data() + r * feature_count_ * 4;
      for (std::size_t k = 0; k < feature_count_; ++k) {
        const FeatureDescriptor& f = features[k];
        row[4 * k + 0] = shift(f.u[0], depths_[r]);
        row[4 * k + 1] = shift(f.u[1], depths_[r]);
        row[4 * k + 2] = shift(f.v[0], depths_[r]);
        row[4 * k + 3] = shift(f.v[1], depths_[r]);
      }
    });
  }

  std::size_t distinct_depths() const { return depths_.size(); }

  /// The shifts of `d`, the valid depth of a pixel of the prepared area: pass to value().
  const std::int16_t* shifts_of(std::uint16_t d) const { return shifts_.data() + row_of_[d] * feature_count_ * 4; }

  /// Feature k (its index in prepare()'s list) at pixel (x, y) whose depth's shifts are `shifts`.
  float value(std::size_t k, int x, int y, const std::int16_t* shifts) const {
    const std::int16_t* s = shifts + 4 * k;
    return static_cast<float>(int{probe(x + s[0], y + s[1])} - int{probe(x + s[2], y + s[3])});
  }

 private:
  static constexpr std::uint32_t kNoRow = std::numeric_limits<std::uint32_t>::max();

  std::uint16_t probe(int x, int y) const {
    x = std::clamp(x, -1, cols_);
    y = std::clamp(y, -1, rows_);
    return probes_[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(x + 1)];
  }

  int cols_ = 0, rows_ = 0, stride_ = 0;
  std::size_t feature_count_ = 0;
  std::vector<std::uint16_t> probes_;     // depth, invalid and a one-pixel border = max depth
  std::vector<std::uint32_t> row_of_;     // depth in mm -> row of shifts_
  std::vector<std::uint16_t> depths_;     // row -> depth
  std::vector<std::int16_t> shifts_;      // row-major: per feature (u.x, u.y, v.x, v.y)
};

}  // namespace handseg
