// Runs the benchmarks and prints, at the end, each handseg figure as a ratio against the
// OpenCV baseline measured in the same run (absolute times drift on shared machines).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) seconds_[run.benchmark_name()] = run.GetAdjustedRealTime();
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    bool header = false;
    for (const auto& [name, ours] : seconds_) {
      const auto at = name.find("_handseg");
      if (at == std::string::npos) continue;
      std::string baseline = name;
      baseline.replace(at, 8, "_OpenCvRTrees");
      auto it = seconds_.find(baseline);
      if (it == seconds_.end()) continue;
      if (!header) std::printf("\nhandseg against cv::ml::RTrees in this run (higher is faster):\n");
      header = true;
      std::printf("  %-40s %8.1fx\n", name.c_str(), it->second / ours);
    }
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
