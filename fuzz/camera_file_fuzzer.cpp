// libFuzzer target: any bytes as a session's camera.yml, opened as a data set opens it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path session = [] {
    const fs::path s =
        fs::temp_directory_path() / ("handseg_camera_fuzzer_" + std::to_string(getpid()));
    fs::create_directories(s / "frames");
    cv::imwrite((s / "frames" / "000000_color.png").string(),
                cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
    cv::imwrite((s / "frames" / "000000_depth.png").string(),
                cv::Mat(4, 4, CV_16U, cv::Scalar(800)));
    return s;
  }();
  std::ofstream(session / "camera.yml", std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const handseg::Session s = handseg::open_session(session);
    (void)s.read_frame(s.frames.at(0));
  } catch (const handseg::Error&) {
  }
  return 0;
}
