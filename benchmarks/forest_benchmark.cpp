// Forest training and voting, side by side with OpenCV's cv::ml::RTrees on the same data
// (d = 229, 60 trees, depth 20, min 10 points, 15 features per node). The ratios are printed
// at the end of the run by benchmarks/main.cpp.

#include <benchmark/benchmark.h>
#include <opencv2/ml.hpp>

#include <map>

#include "benchmark_data.hpp"
#include "handseg/forest/forest_trainer.hpp"

namespace handseg::bench {
namespace {

const Table& table(std::size_t rows) {
  static std::map<std::size_t, Table> cache;
  auto it = cache.find(rows);
  if (it == cache.end()) it = cache.emplace(rows, pixel_like_table(rows, rows)).first;
  return it->second;
}
const Table& held_out() { return table(307200); }

ForestParameters thesis_parameters() {
  ForestParameters p;  // Tab. 3.6 defaults: 60 trees, depth 20, min split 10, mtry floor(sqrt(229)) = 15
  p.threads = 0;
  return p;
}

cv::Mat row_major(const FeatureMatrix& x) {
  cv::Mat m(static_cast<int>(x.rows), static_cast<int>(x.cols), CV_32F);
  for (std::size_t c = 0; c < x.cols; ++c)
    for (std::size_t r = 0; r < x.rows; ++r) m.at<float>(static_cast<int>(r), static_cast<int>(c)) = x.column(c)[r];
  return m;
}

cv::Ptr<cv::ml::RTrees> train_rtrees(const Table& t) {
  auto rtrees = cv::ml::RTrees::create();
  rtrees->setMaxDepth(20);
  rtrees->setMinSampleCount(10);
  rtrees->setActiveVarCount(15);
  rtrees->setCalculateVarImportance(false);
  rtrees->setRegressionAccuracy(0);
  rtrees->setUseSurrogates(false);
  rtrees->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, 60, 0));
  cv::Mat labels(static_cast<int>(t.y.size()), 1, CV_32S);
  for (std::size_t i = 0; i < t.y.size(); ++i) labels.at<int>(static_cast<int>(i)) = t.y[i];
  rtrees->train(cv::ml::TrainData::create(row_major(t.x), cv::ml::ROW_SAMPLE, labels));
  return rtrees;
}

// Models trained once per run and shared by the voting benchmarks (training RTrees takes minutes).
const Forest& our_forest() {
  static const Forest forest = ForestTrainer(thesis_parameters()).train(table(200000).x, table(200000).y).forest;
  return forest;
}
const cv::Ptr<cv::ml::RTrees>& their_forest() {
  static const cv::Ptr<cv::ml::RTrees> rtrees = train_rtrees(table(200000));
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
BENCHMARK(BM_Train_handseg)->Arg(200000)->Arg(1000000)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_Train_OpenCvRTrees(benchmark::State& state) {
  const Table& t = table(static_cast<std::size_t>(state.range(0)));
  cv::Ptr<cv::ml::RTrees> rtrees;
  for (auto _ : state) rtrees = t.x.rows == 200000 ? their_forest() : train_rtrees(t);
  cv::Mat predicted;
  rtrees->predict(row_major(held_out().x), predicted);
  std::vector<std::uint8_t> skin(held_out().y.size());
  for (std::size_t i = 0; i < skin.size(); ++i) skin[i] = predicted.at<float>(static_cast<int>(i)) > 0.5f;
  state.counters["f1"] = f1_score(skin, held_out().y);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Train_OpenCvRTrees)->Arg(200000)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_Votes307200_handseg(benchmark::State& state) {
  const Forest& forest = our_forest();
  for (auto _ : state) benchmark::DoNotOptimize(forest.votes(held_out().x).data());
  state.counters["nodes"] = static_cast<double>(forest.node_count());
  state.SetItemsProcessed(state.iterations() * 307200);
}
BENCHMARK(BM_Votes307200_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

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
