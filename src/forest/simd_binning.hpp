#pragma once
// Binning one point's values: for each column, the number of its edges below the value. The
// edges are padded with +inf to 256 and split into 16 blocks of 16; the bin is 16 x (blocks
// whose last edge is below v) + (edges of that block below v). With AVX-512 (or AVX2) each
// count is one compare of 16 edges and a popcount, where the scalar search takes 8 dependent
// steps; that search was most of the time `handseg forest train` spent before the trees.
// Every kernel gives the scalar search's bins (a test compares them).

#include <cstddef>
#include <cstdint>

#include "core/simd_level.hpp"

namespace handseg::detail {

/// The scalar search: `last` holds the last edges of a column's 16 blocks, `padded` its 256
/// padded edges; v is finite. Branch-free: a cold cache line per value, not eight.
inline std::uint8_t bin_of(const float* last, const float* padded, float v) {
  std::size_t block = 0;
  for (std::size_t step = 8; step > 0; step /= 2) block += last[block + step - 1] < v ? step : 0;
  const float* p = padded + 16 * block;  // block 15 ends in +inf: block <= 15
  std::size_t at = 0;
  for (std::size_t step = 8; step > 0; step /= 2) at += p[at + step - 1] < v ? step : 0;
  return static_cast<std::uint8_t>(16 * block + at);
}

/// out[c] = bin_of(last + 16 c, padded + 256 c, values[c]) for c < cols, with `kernel` (which
/// must run on this CPU; None is the scalar search).
void bin_row(SimdLevel kernel, const float* last, const float* padded, std::size_t cols,
             const float* values, std::uint8_t* out);

}  // namespace handseg::detail
