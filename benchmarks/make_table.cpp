// Writes the benchmarks' pixel-like table as .npy files, to time and measure `handseg forest`
// at any scale: make_benchmark_table ROWS FEATURES.npy LABELS.npy [SEED]

#include <cstdio>
#include <fstream>
#include <string>

#include "benchmark_data.hpp"

namespace {

void write_npy_header(std::ofstream& out, const std::string& descr, const std::string& shape) {
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  out.write("\x93NUMPY\x01\x00", 8);
  const char length[2] = {static_cast<char>(header.size() & 0xFF),
                          static_cast<char>(header.size() >> 8)};
  out.write(length, 2);
  out << header;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s ROWS FEATURES.npy LABELS.npy [SEED]\n", argv[0]);
    return 2;
  }
  const std::size_t rows = std::stoul(argv[1]);
  const std::uint64_t seed = argc > 4 ? std::stoull(argv[4]) : 7;
  std::ofstream features(argv[2], std::ios::binary), labels(argv[3], std::ios::binary);
  write_npy_header(features, "<f4", "(" + std::to_string(rows) + ", 229)");
  write_npy_header(labels, "|u1", "(" + std::to_string(rows) + ",)");
  // In blocks, so that any size fits in memory.
  constexpr std::size_t block = 100000;
  std::vector<float> row_major;
  for (std::size_t first = 0; first < rows; first += block) {
    const std::size_t count = std::min(block, rows - first);
    const auto t = handseg::bench::pixel_like_table(count, seed * 1000003 + first);
    row_major.resize(count * 229);
    for (std::size_t r = 0; r < count; ++r)
      for (std::size_t c = 0; c < 229; ++c) row_major[r * 229 + c] = t.x.column(c)[r];
    features.write(reinterpret_cast<const char*>(row_major.data()),
                   static_cast<std::streamsize>(row_major.size() * 4));
    labels.write(reinterpret_cast<const char*>(t.y.data()),
                 static_cast<std::streamsize>(t.y.size()));
  }
  return features && labels ? 0 : 1;
}
