// libFuzzer target: any bytes as a .npy table and as a CSV table, read as `handseg forest` reads
// them (from a file: the readers take paths).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "handseg/core/error.hpp"
#include "table_io.hpp"

namespace {

const std::string& scratch_file(const char* extension) {
  static const std::string npy = "/tmp/handseg_table_fuzzer_" + std::to_string(getpid()) + ".npy";
  static const std::string csv = "/tmp/handseg_table_fuzzer_" + std::to_string(getpid()) + ".csv";
  return std::string(extension) == ".npy" ? npy : csv;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const char* extension : {".npy", ".csv"}) {
    const std::string& path = scratch_file(extension);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    try {
      if (std::string(extension) == ".npy") {
        (void)handseg::cli::read_npy(path);
        (void)handseg::cli::read_labels(path, 0);
      } else {
        (void)handseg::cli::read_csv(path, "label");
      }
    } catch (const handseg::Error&) {
    }
  }
  return 0;
}
