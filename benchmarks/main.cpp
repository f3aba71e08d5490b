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
    // With --benchmark_repetitions the median stands for the entry (it is reported last).
    for (const auto& run : runs) {
      if (run.iterations <= 0) continue;
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      seconds_[run.run_name.str()] =
          run.real_accumulated_time / static_cast<double>(run.iterations);
    }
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
      if (!header)
        std::printf("\nhandseg against cv::ml::RTrees in this run (higher is faster):\n");
      header = true;
      std::printf("  %-40s %8.1fx\n", name.c_str(), it->second / ours);
    }
    // Our trees on RTrees's precomputed features against RTrees (generated frame, forests trained
    // alike; real frame, the same forest in both): the ratio target.
    const std::pair<const char*, const char*> same_rows[] = {
        {"BM_FramePrecomputedVotes/real_time", "BM_FrameVotes_OpenCvRTrees/real_time"},
        {"BM_RealFramePrecomputed_handseg/real_time",
         "BM_RealFramePrecomputed_OpenCvRTrees/real_time"}};
    for (const auto& [our_name, their_name] : same_rows) {
      const auto ours = seconds_.find(our_name);
      const auto theirs = seconds_.find(their_name);
      if (ours == seconds_.end() || theirs == seconds_.end()) continue;
      const double ratio = theirs->second / ours->second;
      std::printf("\n%s: %.1fx RTrees on the same precomputed features  target >= 20x: %s\n",
                  our_name, ratio, ratio >= 20.0 ? "met" : "NOT met");
    }
    // The per-frame targets (640x480, the thesis's forest, planes included).
    const std::pair<const char*, double> targets[] = {
        {"BM_FrameVotes_handseg/real_time", 100.0},
        {"BM_FrameMaskEarlyExit_handseg/real_time", 40.0},
        {"BM_FrameVotesRoi/real_time", 8.0}};
    header = false;
    for (const auto& [name, target_ms] : targets) {
      auto it = seconds_.find(name);
      if (it == seconds_.end()) continue;
      if (!header) std::printf("\nper-frame targets (this run):\n");
      header = true;
      const double ms = it->second * 1000.0;
      std::printf("  %-40s %8.1f ms  target <= %.0f ms: %s\n", name, ms, target_ms,
                  ms <= target_ms ? "met" : "NOT met");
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
