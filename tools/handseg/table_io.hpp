#pragma once
// Tables for `handseg forest`: CSV with a header, NumPy .npy matrices, streamed into bins.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "forest/binned_matrix.hpp"
#include "handseg/forest/feature_matrix.hpp"

namespace handseg::cli {

/// A table of features with column names and, when asked for, labels.
struct Table {
  std::vector<std::string> names;
  FeatureMatrix values;
  Labels labels;
};

/// A CSV file with a header row; the column `label_column` (if not empty) becomes the labels.
Table read_csv(const std::string& path, const std::string& label_column);

/// Header of a 2-D (or 1-D) .npy file of float32, float64 or integer values.
struct NpyInfo {
  std::size_t rows = 0;
  std::size_t cols = 0;
  char type = 'f';       // 'f' float, 'i' signed, 'u' unsigned
  std::size_t item = 4;  // bytes per value
  bool fortran = false;
  std::size_t data_offset = 0;
};
NpyInfo read_npy_header(const std::string& path);

/// The whole .npy matrix as floats.
FeatureMatrix read_npy(const std::string& path);

/// Calls each(first_row, count, rows) for consecutive chunks of a .npy matrix, rows row-major
/// floats, every value checked finite on `threads` threads (the error names the row) unless
/// `check_values` is false.
void for_npy_chunks(const std::string& path, std::size_t chunk_rows,
                    const std::function<void(std::size_t, std::size_t, const float*)>& each,
                    int threads = 0, bool check_values = true);

/// Bins a .npy matrix chunk by chunk, without holding its floats: edges from a subsample of rows.
BinnedMatrix read_npy_binned(const std::string& path, const BinningParameters& binning,
                             int threads);

/// Labels (0/1) from a 1-D .npy or a one-column CSV.
Labels read_labels(const std::string& path, std::size_t expected);

void write_votes(const std::string& path, const std::vector<std::uint8_t>& votes);
/// Soft votes (Forest::probabilities) as float32 .npy or a CSV column named "probability".
void write_probabilities(const std::string& path, const std::vector<float>& probabilities);

}  // namespace handseg::cli
