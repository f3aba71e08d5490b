#pragma once
// Runs the handseg tool as a user would and collects its exit status and output.

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <cstdio>
#include <string>

#include "support/temporary_folder.hpp"

namespace handseg::testing {

struct Outcome {
  int status;
  std::string output;  // stdout and stderr together
};

/// Runs `program` (the built handseg tool unless given) with `arguments`.
inline Outcome run(const std::string& arguments, const std::string& program = HANDSEG_CLI) {
  const std::string command = program + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
    output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// A small generated data set in folder/data and a model trained on it, folder/m.model.
inline Outcome generate_and_train(const std::string& folder, int frames,
                                  const std::string& train_options) {
  const std::string data = folder + "/data";
  const Outcome generated = run("generate " + data + " --sessions 2 --frames " +
                                std::to_string(frames) + " --size 96x72 --quiet");
  if (generated.status != 0) return generated;
  return run("train " + data + " --model " + folder + "/m.model " + train_options + " --quiet");
}

inline bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A test suite sharing one temporary folder with a small data set (data/) and a model trained
/// on it (m.model), made once for the suite.
class TrainedModelSuite : public ::testing::Test {
 protected:
  static void set_up(const std::string& name, int frames, const std::string& train_options) {
    folder_ = new TemporaryFolder(name);
    const Outcome train = generate_and_train(folder_->path().string(), frames, train_options);
    ASSERT_EQ(train.status, 0) << train.output;
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static std::filesystem::path path(const std::string& p) { return folder_->path() / p; }
  static std::string model() { return path("m.model").string(); }
  inline static TemporaryFolder* folder_ = nullptr;
};

}  // namespace handseg::testing
