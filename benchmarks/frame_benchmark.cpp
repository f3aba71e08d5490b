// Per-frame segmentation speed (640x480, the thesis's forest: 60 trees, depth 20, all 229
// features), stage by stage, with cv::ml::RTrees predicting the same pixels from precomputed
// features as the baseline. The forest is trained once per run on generated desk scenes.

#include <benchmark/benchmark.h>

#include <cstdio>

#include "benchmark_data.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/model.hpp"
#include "handseg/labeling/training_points.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg::bench {
namespace {

struct FrameSetup {
  Model model;
  FeatureMatrix x;  // the training points
  Labels y;
  Frame frame;             // a frame of a scene the forest has not seen
  cv::Mat frame_features;  // its valid-depth pixels x 229, row-major, for RTrees
  cv::Rect roi;            // 0.2 m x 0.2 m around the hand
};

// 6 sessions x 8 frames x (1000 + 1000) points = 96,000 training points.
const FrameSetup& setup() {
  static const FrameSetup s = [] {
    FrameSetup s;
    const HandFeatures features = make_hand_features();
    std::vector<std::uint16_t> all(features.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint16_t>(i);
    const std::vector<FeatureDescriptor> descriptors = features.descriptors(all);
    PlaneMask planes = features.planes_needed(all);
    std::vector<std::vector<float>> columns(all.size());
    PreparedFrame prepared;
    for (int session = 0; session < 6; ++session) {
      const SyntheticSession generated =
          generate_session(SceneParameters(), 8, 100 + static_cast<std::uint64_t>(session));
      for (std::size_t i = 0; i < generated.frames.size(); ++i) {
        const SyntheticFrame& f = generated.frames[i];
        features.prepare(f.frame, planes, prepared, 0);
        const TrainingPoints points =
            draw_training_points(f.exact_mask, f.frame.depth, {}, session * 100 + i);
        std::vector<float> values(points.pixels.size() * all.size());
        HandFeatures::extract(prepared, descriptors, points.pixels, values.data(),
                              points.pixels.size());
        for (std::size_t j = 0; j < all.size(); ++j)
          columns[j].insert(
              columns[j].end(),
              values.begin() + static_cast<std::ptrdiff_t>(j * points.pixels.size()),
              values.begin() + static_cast<std::ptrdiff_t>((j + 1) * points.pixels.size()));
        s.y.insert(s.y.end(), points.labels.begin(), points.labels.end());
      }
    }
    s.x = FeatureMatrix(s.y.size(), all.size());
    for (std::size_t j = 0; j < all.size(); ++j)
      std::copy(columns[j].begin(), columns[j].end(), s.x.column(j));
    ForestParameters p;  // Tab. 3.6
    s.model.features = FeatureSpace::hand(features);
    s.model.selected = all;
    s.model.forest = ForestTrainer(p).train(s.x, s.y).forest;
    s.model.skin_threshold = 30;

    const SyntheticSession test = generate_session(SceneParameters(), 1, 999);
    s.frame = test.frames[0].frame;
    // The RoI: 0.2 m at the hand's depth, about 175 px at 0.6 m.
    cv::Mat hand = test.frames[0].exact_mask == 128;
    const cv::Rect box = cv::boundingRect(hand);
    const cv::Point centre(box.x + box.width / 2, box.y + box.height / 2);
    s.roi = cv::Rect(centre.x - 87, centre.y - 87, 175, 175) & cv::Rect(0, 0, 640, 480);

    features.prepare(s.frame, planes, prepared, 0);
    std::vector<cv::Point> pixels;
    for (int y = 0; y < s.frame.rows(); ++y)
      for (int x = 0; x < s.frame.cols(); ++x)
        if (is_valid_depth(s.frame.depth.at<std::uint16_t>(y, x))) pixels.emplace_back(x, y);
    std::vector<float> values(pixels.size() * all.size());
    HandFeatures::extract(prepared, descriptors, pixels, values.data(), pixels.size());
    s.frame_features.create(static_cast<int>(pixels.size()), static_cast<int>(all.size()), CV_32F);
    for (std::size_t j = 0; j < all.size(); ++j)
      for (std::size_t r = 0; r < pixels.size(); ++r)
        s.frame_features.at<float>(static_cast<int>(r), static_cast<int>(j)) =
            values[j * pixels.size() + r];
    std::size_t splits = 0, depth_splits = 0;
    for (const Tree& t : s.model.forest.trees())
      for (const TreeNode& n : t.nodes)
        if (!n.is_leaf()) {
          ++splits;
          depth_splits += features.uses_depth(n.feature);
        }
    std::fprintf(stderr,
                 "frame benchmarks: forest of %zu nodes (%.0f %% of splits on depth) from %zu "
                 "points; %d valid pixels; RoI %dx%d\n",
                 s.model.forest.node_count(),
                 100.0 * static_cast<double>(depth_splits) / static_cast<double>(splits),
                 s.y.size(), s.frame_features.rows, s.roi.width, s.roi.height);
    return s;
  }();
  return s;
}

const Segmenter& segmenter() {
  static const Segmenter segmenter(setup().model, 0);
  return segmenter;
}

// OpenCV's forest on the same points with the closest settings, trained once per run.
const cv::Ptr<cv::ml::RTrees>& rtrees() {
  static const cv::Ptr<cv::ml::RTrees> forest = train_rtrees(setup().x, setup().y);
  return forest;
}

void BM_FramePlanes(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  const HandFeatures features = setup().model.features.hand_features();
  const PlaneMask planes = features.planes_needed(setup().model.selected);
  PreparedFrame prepared;
  features.prepare(setup().frame, planes, prepared,
                   0);  // the first frame also makes the Gabor kernels' spectra
  for (auto _ : state) features.prepare(setup().frame, planes, prepared, 0);
  state.counters["planes"] = static_cast<double>(planes.count());
}
BENCHMARK(BM_FramePlanes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameVotes_handseg(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().segment(
      setup().frame, w,
      {SegmentOutput::votes});  // the first frame also makes the Gabor kernels' spectra
  for (auto _ : state)
    benchmark::DoNotOptimize(segmenter().segment(setup().frame, w, {SegmentOutput::votes}).data);
}
BENCHMARK(BM_FrameVotes_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameTraversal(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().prepare(setup().frame, w);
  for (auto _ : state) benchmark::DoNotOptimize(segmenter().prepared_votes(setup().frame, w).data);
}
BENCHMARK(BM_FrameTraversal)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameMaskEarlyExit_handseg(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().segment(
      setup().frame, w,
      SegmentRequest().exactly());  // the first frame also makes the Gabor kernels' spectra
  for (auto _ : state)
    benchmark::DoNotOptimize(
        segmenter().segment(setup().frame, w, SegmentRequest().exactly()).data);
}
BENCHMARK(BM_FrameMaskEarlyExit_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

// RTrees has no early exit and no coarse-to-fine path: every mask is its full vote.
void time_rtrees_prediction(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  rtrees();
  cv::Mat predicted;
  for (auto _ : state) rtrees()->predict(setup().frame_features, predicted);
}

void BM_FrameMaskEarlyExit_OpenCvRTrees(benchmark::State& state) {
  time_rtrees_prediction(state);
}
BENCHMARK(BM_FrameMaskEarlyExit_OpenCvRTrees)->Unit(benchmark::kMillisecond)->UseRealTime();

// The default mask: coarse to fine, its early exit at a risk (docs/performance.md).
void BM_FrameMaskCoarseToFine_handseg(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().segment(setup().frame, w);  // the first frame also makes the Gabor kernels' spectra
  for (auto _ : state) benchmark::DoNotOptimize(segmenter().segment(setup().frame, w).data);
}
BENCHMARK(BM_FrameMaskCoarseToFine_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameMaskCoarseToFine_OpenCvRTrees(benchmark::State& state) {
  time_rtrees_prediction(state);
}
BENCHMARK(BM_FrameMaskCoarseToFine_OpenCvRTrees)->Unit(benchmark::kMillisecond)->UseRealTime();

// Our forest on the same precomputed features as RTrees: the traversal without lazy features.
void BM_FramePrecomputedVotes(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  const cv::Mat& m = setup().frame_features;
  std::vector<std::uint8_t> votes(static_cast<std::size_t>(m.rows));
  for (auto _ : state)
    setup().model.forest.votes_of_rows(m.ptr<float>(0), votes.size(), votes.data());
}
BENCHMARK(BM_FramePrecomputedVotes)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with each walk: 0 scalar, 1 AVX2, 2 AVX-512 (skipped where the CPU lacks it), and
// the tiles of 64 walked point by point in lock-step (0) or node by node as a mask (1).
void BM_FrameWalkKernel(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Forest forest = setup().model.forest;
  const auto kernel = static_cast<Forest::WalkKernel>(state.range(0));
  const bool tile_walk = state.range(1) != 0;
  if (!forest.can_walk_with(kernel) || (tile_walk && kernel == Forest::WalkKernel::Scalar)) {
    state.SkipWithError("this CPU lacks the kernel");
    return;
  }
  forest.select_walk(kernel);
  forest.select_tile_walk(tile_walk);
  const cv::Mat& m = setup().frame_features;
  std::vector<std::uint8_t> votes(static_cast<std::size_t>(m.rows));
  for (auto _ : state) forest.votes_of_rows(m.ptr<float>(0), votes.size(), votes.data());
}
BENCHMARK(BM_FrameWalkKernel)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The traversal with the tiles walked in lock-step, point by point, as before the tile walk.
void BM_FrameTraversalLockStep(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Model model = setup().model;
  model.forest.select_tile_walk(false);
  const Segmenter lock_step(model, 0);
  Segmenter::Workspace w;
  lock_step.prepare(setup().frame, w);
  for (auto _ : state) benchmark::DoNotOptimize(lock_step.prepared_votes(setup().frame, w).data);
}
BENCHMARK(BM_FrameTraversalLockStep)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameTraversalRoi(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().prepare(setup().frame, w);
  for (auto _ : state)
    benchmark::DoNotOptimize(segmenter().prepared_votes(setup().frame, w, setup().roi).data);
}
BENCHMARK(BM_FrameTraversalRoi)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameVotesRoi(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  segmenter().segment(setup().frame, w,
                      {SegmentOutput::votes,
                       setup().roi});  // the first frame also makes the Gabor kernels' spectra
  for (auto _ : state)
    benchmark::DoNotOptimize(
        segmenter().segment(setup().frame, w, {SegmentOutput::votes, setup().roi}).data);
}
BENCHMARK(BM_FrameVotesRoi)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FramePostFilter(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  Segmenter::Workspace w;
  const cv::Mat votes = segmenter().segment(setup().frame, w, {SegmentOutput::votes});
  for (auto _ : state)
    benchmark::DoNotOptimize(segmenter().post_filtered(setup().frame, w, votes).data);
}
BENCHMARK(BM_FramePostFilter)->Unit(benchmark::kMillisecond)->UseRealTime();

// The baseline: the same frame's pixels, features precomputed (not timed), through RTrees.
void BM_FrameVotes_OpenCvRTrees(benchmark::State& state) {
  setup();  // made once per run, outside the timing
  rtrees();
  cv::Mat predicted;
  for (auto _ : state) rtrees()->predict(setup().frame_features, predicted);
}
BENCHMARK(BM_FrameVotes_OpenCvRTrees)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace handseg::bench
