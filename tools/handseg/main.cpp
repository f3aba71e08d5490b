// The handseg command-line tool: one subcommand per job.
//
// It is built twice from this file. `handseg-images` runs every command. `handseg` runs the
// commands that need no image files (forest, inspect) itself and hands the others to
// `handseg-images` beside it: it does not link OpenCV's imgcodecs, whose Debian build loads
// about 120 more libraries at every start, a cost every command would pay (docs/cli.md).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#if defined(HANDSEG_IMAGE_TOOL)
#include <unistd.h>

#include <filesystem>
#endif

#include "cli.hpp"
#include "usage.hpp"

// A command that needs images: its function here, or none where `handseg-images` runs it.
#if defined(HANDSEG_IMAGE_TOOL)
#define HANDSEG_IMAGE_COMMAND(function) nullptr
#else
#define HANDSEG_IMAGE_COMMAND(function) function
#endif

namespace handseg::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"demo", "generate scenes, train, evaluate and write a report (the main job)", usage::demo,
       HANDSEG_IMAGE_COMMAND(run_demo)},
      {"train", "train a segmentation model on a data set", usage::train,
       HANDSEG_IMAGE_COMMAND(run_train)},
      {"segment", "segment frames: votes map, mask and overlay per frame", usage::segment,
       HANDSEG_IMAGE_COMMAND(run_segment)},
      {"evaluate", "score a model on a data set for every threshold, with plots", usage::evaluate,
       HANDSEG_IMAGE_COMMAND(run_evaluate)},
      {"experiment", "the thesis's experiments on a data set, as a Markdown report",
       usage::experiment, HANDSEG_IMAGE_COMMAND(run_experiment)},
      {"live", "segment a camera, recording or folder frame by frame, with fps", usage::live,
       HANDSEG_IMAGE_COMMAND(run_live)},
      {"capture", "collect a training session from a camera or recording, then label it",
       usage::capture, HANDSEG_IMAGE_COMMAND(run_capture)},
      {"label", "ground truth from a reference frame or the nearest object, with review images",
       usage::label, HANDSEG_IMAGE_COMMAND(run_label)},
      {"features", "print the feature values of a frame at given pixels (CSV)", usage::features,
       HANDSEG_IMAGE_COMMAND(run_features)},
      {"forest", "train, apply and inspect a forest on tabular data (CSV / .npy)", usage::forest,
       run_forest},
      {"generate", "write a data set of generated RGB-D desk scenes with exact masks",
       usage::generate, HANDSEG_IMAGE_COMMAND(run_generate)},
      {"inspect", "print a readable summary of a model file", usage::inspect, run_inspect},
      {"register", "keep a data set's depth registration in a model trained without one",
       usage::register_depth, HANDSEG_IMAGE_COMMAND(run_register)},
  };
  return all;
}

}  // namespace handseg::cli

namespace {

void print_overview() {
  std::printf("%s", handseg::cli::usage::overview);
  for (const auto& c : handseg::cli::commands()) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf("\nRun 'handseg COMMAND --help' for a command's options.\n");
}

// docs/cli-reference.md: every command's --help, made from the same texts (the options are
// declared there once; tests/tools/cli_test.cpp checks that the file is up to date).
void print_reference() {
  std::printf(
      "# Command reference\n\nEvery command's `--help`, as the tool prints it; made by `handseg "
      "help --markdown`\n"
      "(`scripts/cli-reference.sh`). docs/cli.md has examples.\n");
  for (const auto& c : handseg::cli::commands())
    std::printf("\n## handseg %s\n\n%s.\n\n```\n%s```\n", c.name, c.summary, c.usage);
}

#if defined(HANDSEG_IMAGE_TOOL)
// Runs `handseg-images` from this program's folder with the same arguments; returns only when
// it cannot be started.
int run_image_tool(const char* command, char** argv) {
  std::error_code error;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) self = argv[0];
  const std::filesystem::path tool = self.parent_path() / HANDSEG_IMAGE_TOOL;
  ::execv(tool.c_str(), argv);
  std::fprintf(stderr, "handseg %s: error: this command runs in %s, which cannot be started: %s\n",
               command, tool.c_str(), std::strerror(errno));
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  using namespace handseg::cli;
  // OpenCV's documented cap on the pixels an image may declare, checked before decoding: 2^26
  // (8192 x 8192) instead of its 2^30, so that a small crafted file cannot make the tool decode
  // gigabytes. A value the user set is kept.
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", "67108864", 0);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 2 && args[0] == "help" && args[1] == "--markdown") {
    print_reference();
    return 0;
  }
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::printf("handseg %s\n", HANDSEG_VERSION);
    return 0;
  }
  for (const auto& c : commands()) {
    if (args[0] != c.name) continue;
    std::vector<std::string> rest(args.begin() + 1, args.end());
    for (const auto& a : rest)
      if (a == "--help" || a == "-h") {
        std::printf("%s", c.usage);
        return 0;
      }
#if defined(HANDSEG_IMAGE_TOOL)
    if (c.run == nullptr) return run_image_tool(c.name, argv);
#endif
    try {
      return c.run(rest);
    } catch (const UsageError& e) {
      // The error alone, last: the usage text would bury it.
      std::fprintf(stderr, "handseg %s: %s\nRun 'handseg %s --help' for its options.\n", c.name,
                   e.what(), c.name);
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "handseg %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::vector<std::string> names;
  for (const auto& c : commands()) names.push_back(c.name);
  const std::optional<std::string> near = closest_name(args[0], names);
  std::fprintf(stderr, "handseg: unknown command '%s'%s\nRun 'handseg --help' for the commands.\n",
               args[0].c_str(), near ? (" (did you mean " + *near + "?)").c_str() : "");
  return 2;
}
