// Forest training and voting, side by side with OpenCV's cv::ml::RTrees on the same data
// (d = 229, 60 trees, depth 20, min 10 points, 15 features per node). The ratios are printed
// at the end of the run by benchmarks/main.cpp.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "benchmark_data.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::bench {
namespace {

const Table& table(std::size_t rows) {
  static std::map<std::size_t, Table> cache;
  auto it = cache.find(rows);
  if (it == cache.end()) it = cache.emplace(rows, pixel_like_table(rows, rows)).first;
  return it->second;
}
const Table& held_out() {
  return table(307200);
}

ForestParameters thesis_parameters() {
  ForestParameters
      p;  // Tab. 3.6 defaults: 60 trees, depth 20, min split 10, mtry floor(sqrt(229)) = 15
  p.threads = 0;
  return p;
}

// Models trained once per run and shared by the voting benchmarks (training RTrees takes minutes).
const Forest& our_forest() {
  static const Forest forest =
      ForestTrainer(thesis_parameters()).train(table(200000).x, table(200000).y).forest;
  return forest;
}
const cv::Ptr<cv::ml::RTrees>& their_forest() {
  static const cv::Ptr<cv::ml::RTrees> rtrees = train_rtrees(table(200000).x, table(200000).y);
  return rtrees;
}

void BM_Train_handseg(benchmark::State& state) {
  const Table& t = table(static_cast<std::size_t>(state.range(0)));
  TrainingResult result;
  for (auto _ : state) result = ForestTrainer(thesis_parameters()).train(t.x, t.y);
  const auto votes = result.forest.votes(held_out().x);
  std::vector<std::uint8_t> skin(votes.size());
  for (std::size_t i = 0; i < votes.size(); ++i) skin[i] = votes[i] > 30;
  state.counters["f1"] = f1_score(skin, held_out().y);
  state.counters["nodes"] = static_cast<double>(result.forest.node_count());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Train_handseg)
    ->Arg(200000)
    ->Arg(1000000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_Train_OpenCvRTrees(benchmark::State& state) {
  const Table& t = table(static_cast<std::size_t>(state.range(0)));
  cv::Ptr<cv::ml::RTrees> rtrees;
  for (auto _ : state) rtrees = t.x.rows == 200000 ? their_forest() : train_rtrees(t.x, t.y);
  cv::Mat predicted;
  rtrees->predict(row_major(held_out().x), predicted);
  std::vector<std::uint8_t> skin(held_out().y.size());
  for (std::size_t i = 0; i < skin.size(); ++i)
    skin[i] = predicted.at<float>(static_cast<int>(i)) > 0.5f;
  state.counters["f1"] = f1_score(skin, held_out().y);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Train_OpenCvRTrees)
    ->Arg(200000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_Votes307200_handseg(benchmark::State& state) {
  const Forest& forest = our_forest();
  held_out();  // made outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(forest.votes(held_out().x).data());
  state.counters["nodes"] = static_cast<double>(forest.node_count());
  state.SetItemsProcessed(state.iterations() * 307200);
}
BENCHMARK(BM_Votes307200_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with the tiles walked in lock-step, point by point: these rows are random points of
// many frames, where neighbouring rows share few paths (the tile walk's worst case).
void BM_Votes307200_LockStep(benchmark::State& state) {
  Forest forest = our_forest();
  forest.select_tile_walk(false);
  held_out();  // made outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(forest.votes(held_out().x).data());
  state.SetItemsProcessed(state.iterations() * 307200);
}
BENCHMARK(BM_Votes307200_LockStep)->Unit(benchmark::kMillisecond)->UseRealTime();

// Soft votes (Forest::probabilities) of the same rows: the lock-step walk writing leaves.
void BM_Probabilities307200_handseg(benchmark::State& state) {
  const Forest& forest = our_forest();
  held_out();  // made outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(forest.probabilities(held_out().x).data());
  state.SetItemsProcessed(state.iterations() * 307200);
}
BENCHMARK(BM_Probabilities307200_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

// Loading the 200k-point forest's model file (1.25M nodes, 15 MB), as `forest predict` does.
void BM_LoadModel(benchmark::State& state) {
  TabularModel model;
  for (std::size_t c = 0; c < our_forest().feature_count(); ++c)
    model.column_names.push_back("c" + std::to_string(c));
  model.forest = our_forest();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "handseg_benchmark_load.model";
  save_model(model, path);
  for (auto _ : state) benchmark::DoNotOptimize(load_tabular_model(path).forest.node_count());
  std::filesystem::remove(path);
  state.counters["nodes"] = static_cast<double>(model.forest.node_count());
}
BENCHMARK(BM_LoadModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Votes307200_OpenCvRTrees(benchmark::State& state) {
  const auto& rtrees = their_forest();
  const cv::Mat x = row_major(held_out().x);
  cv::Mat predicted;
  for (auto _ : state) rtrees->predict(x, predicted);
  state.SetItemsProcessed(state.iterations() * 307200);
}
BENCHMARK(BM_Votes307200_OpenCvRTrees)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace handseg::bench
