#pragma once
// A fresh folder under the system's temporary directory, removed at the end of the test.

#include <filesystem>
#include <random>
#include <string>

namespace handseg::testing {

class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("handseg_test_" + name + "_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path_);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace handseg::testing
