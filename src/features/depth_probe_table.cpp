// DepthProbeTable's row kernel: a row's depth features from the table, by SIMD gathers where
// the CPU has them.

#include "features/depth_probe_table.hpp"

#include "features/simd_depth_features.hpp"

namespace handseg {

void DepthProbeTable::values_of_row(const std::int32_t* xs, std::size_t n, int y,
                                    const std::uint16_t* depth_row, const std::uint16_t* out_rows,
                                    float* out, std::size_t out_stride) const {
  constexpr std::size_t chunk = 64;
  std::int32_t rows[chunk];
  for (std::size_t first = 0; first < n; first += chunk) {
    const std::size_t m = std::min(chunk, n - first);
    for (std::size_t i = 0; i < m; ++i)
      rows[i] = static_cast<std::int32_t>(row_of_[depth_row[xs[first + i]]] * feature_count_ * 2);
    if (simd_ != detail::SimdLevel::None) {
      const detail::ProbeTableView view{probes_.data(), stride_,        cols_,
                                        rows_,          shifts_.data(), own_.data()};
      detail::simd_depth_features(simd_, view, feature_count_, rows, xs + first, y, m, out_rows,
                                  out + first, out_stride);
      continue;
    }
    for (std::size_t k = 0; k < feature_count_; ++k) {
      float* o = out + out_rows[k] * out_stride + first;
      for (std::size_t i = 0; i < m; ++i)
        o[i] = value(k, xs[first + i], y, shifts_.data() + rows[i]);
    }
  }
}

}  // namespace handseg
