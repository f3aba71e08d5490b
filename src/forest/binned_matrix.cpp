// BinnedMatrix's searches of a value's bin, by the kernels of simd_binning.hpp.

#include "forest/binned_matrix.hpp"

#include "forest/simd_binning.hpp"

namespace handseg {

std::uint8_t BinnedMatrix::bin(std::size_t c, float v) const {
  return detail::bin_of(block_last_.data() + c * 16, padded_.data() + c * 256, v);
}

void BinnedMatrix::bin_row(detail::SimdLevel kernel, const float* values, std::uint8_t* out) const {
  detail::bin_row(kernel, block_last_.data(), padded_.data(), cols_, values, out);
}

}  // namespace handseg
