// libFuzzer target: any bytes as an OpenNI recording's property records, read without OpenNI as
// `handseg live --oni` and `capture --oni` read them.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "handseg/camera/oni_recording_info.hpp"
#include "handseg/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("handseg_oni_fuzzer_" + std::to_string(getpid()) + ".oni");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)handseg::read_oni_recording_info(path);
  } catch (const handseg::Error&) {
  }
  (void)handseg::oni_streams_begun(path);
  return 0;
}
