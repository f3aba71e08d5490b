// The handseg command-line tool: one subcommand per job.

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli.hpp"
#include "usage.hpp"

namespace handseg::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"demo", "generate scenes, train, evaluate and write a report (the main job)", usage::demo, run_demo},
      {"train", "train a segmentation model on a data set", usage::train, run_train},
      {"segment", "segment frames: votes map, mask and overlay per frame", usage::segment, run_segment},
      {"evaluate", "score a model on a data set for every threshold, with plots", usage::evaluate, run_evaluate},
      {"experiment", "the thesis's experiments on a data set, as a Markdown report", usage::experiment, run_experiment},
      {"live", "segment a camera, recording or folder frame by frame, with fps", usage::live, run_live},
      {"capture", "collect a training session from a camera or recording, then label it", usage::capture, run_capture},
      {"label", "ground truth from a session's reference frame, with review images", usage::label, run_label},
      {"features", "print the feature values of a frame at given pixels (CSV)", usage::features, run_features},
      {"forest", "train, apply and inspect a forest on tabular data (CSV / .npy)", usage::forest, run_forest},
      {"generate", "write a data set of generated RGB-D desk scenes with exact masks", usage::generate, run_generate},
      {"inspect", "print a readable summary of a model file", usage::inspect, run_inspect},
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

}  // namespace

int main(int argc, char** argv) {
  using namespace handseg::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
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
    try {
      return c.run(rest);
    } catch (const UsageError& e) {
      std::fprintf(stderr, "handseg %s: %s\n\n%s", c.name, e.what(), c.usage);
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "handseg %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "handseg: unknown command '%s'\n\n", args[0].c_str());
  print_overview();
  return 2;
}
