#pragma once
// Runs the handseg tool as a user would and collects its exit status and output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace handseg::testing {

struct Outcome {
  int status;
  std::string output;  // stdout and stderr together
};

inline Outcome run(const std::string& arguments) {
  const std::string command = std::string(HANDSEG_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace handseg::testing
