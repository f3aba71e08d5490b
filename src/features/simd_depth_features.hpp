#pragma once
// Depth features (3.19) of up to 16 pixels per register from the depth probe table, with SIMD
// gathers: per feature, the two probes' shifts (one 32-bit gather each, from the pixel's row of
// shifts), clamp to the bordered depth copy, and the two depths (one gather each). Chosen at run
// time like the tree walk; DepthProbeTable's scalar loop is the fallback and the reference.
// A probe whose shift is zero at every depth of the table (half of the thesis's pairs have u or
// v = (0, 0), §3.2.2) reads the pixel's own depth, loaded once per 16 pixels: no gathers.

#include <cstddef>
#include <cstdint>

#include "core/simd_level.hpp"

namespace handseg::detail {

/// The probe table as the kernels read it.
struct ProbeTableView {
  const std::uint16_t*
      probes;              // depth with a one-pixel border, row stride `stride`, one spare element
  int stride, cols, rows;  // cols x rows: the frame
  const std::int32_t* shifts;  // per distinct depth and feature: u then v, each dx | dy << 16
  const std::uint8_t* own;  // per feature: bit 0 (u), bit 1 (v) when that probe is the pixel itself
};

/// For i < n and each of `features` features k: out[out_rows[k] * out_stride + i] = the depth
/// feature k of pixel (xs[i], y), whose row of shifts starts at shift_rows[i]. `kernel` must not
/// be None and must run on this CPU.
void simd_depth_features(SimdLevel kernel, const ProbeTableView& table, std::size_t features,
                         const std::int32_t* shift_rows, const std::int32_t* xs, int y,
                         std::size_t n, const std::uint16_t* out_rows, float* out,
                         std::size_t out_stride);

}  // namespace handseg::detail
