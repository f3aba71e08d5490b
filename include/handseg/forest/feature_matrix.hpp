#pragma once
// Training points as a column-major float matrix with one label per row.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/error.hpp"

namespace handseg {

/// rows x cols float values, column-major: values[col * rows + row].
struct FeatureMatrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<float> values;

  FeatureMatrix() = default;
  /// rows x cols zeros. A large matrix is offered to the kernel for huge pages before it is
  /// filled, so that filling it takes a few page faults instead of one per 4 KiB.
  FeatureMatrix(std::size_t rows, std::size_t cols);

  float* column(std::size_t c) { return values.data() + c * rows; }
  const float* column(std::size_t c) const { return values.data() + c * rows; }
  float at(std::size_t r, std::size_t c) const { return values[c * rows + r]; }
};

/// Class labels: 0 non-skin, 1 skin.
using Labels = std::vector<std::uint8_t>;

/// Throws naming the first problem: a non-finite value, a label other than 0/1, a length mismatch.
inline void validate_training_data(const FeatureMatrix& x, const Labels& y,
                                   const std::string& what) {
  if (x.rows == 0 || x.cols == 0)
    detail::fail(what, ": there are no training points or no features");
  if (x.values.size() != x.rows * x.cols)
    detail::fail(what, ": the matrix holds ", x.values.size(), " values for ", x.rows, "x", x.cols);
  if (y.size() != x.rows)
    detail::fail(what, ": ", y.size(), " labels for ", x.rows, " points (they must be as many)");
  if (x.rows >= (std::size_t{1} << 31))
    detail::fail(what, ": more than 2^31 points are not supported");
  for (std::size_t r = 0; r < y.size(); ++r)
    if (y[r] > 1)
      detail::fail(what, ": label of point ", r, " is ", int(y[r]), " (labels are 0 or 1)");
  for (std::size_t c = 0; c < x.cols; ++c) {
    const float* column = x.column(c);
    for (std::size_t r = 0; r < x.rows; ++r)
      if (!std::isfinite(column[r]))
        detail::fail(what, ": feature ", c, " of point ", r, " is ", column[r],
                     " (values must be finite)");
  }
}

}  // namespace handseg
