// Per-frame speed on what users run: a real 640x480 Kinect frame of the NTU gesture data (from
// ../shared/data/ntu; skipped with a message when absent) and the installed default model, a
// forest of real size (60 trees, about 489,000 nodes, trained on 759,000 points of real and
// generated frames).

#include <benchmark/benchmark.h>

#include <filesystem>

#include "handseg/io/default_model.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/labeling/roi.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg::bench {
namespace {

const std::filesystem::path kFrame = std::filesystem::path(HANDSEG_SHARED_DATA) / "ntu" / "P04_G03_03";

// The frame, or an empty one when the shared recordings are not there.
const Frame& real_frame() {
  static const Frame frame = [] {
    if (!std::filesystem::exists(kFrame.string() + "_color.jpg")) return Frame{};
    Intrinsics kinect;  // the data set's generic Kinect v1 focal length
    kinect.fx = 529;
    kinect.fy = 526;
    return read_frame(kFrame.string() + "_color.jpg", kFrame.string() + "_depth.png", kinect);
  }();
  return frame;
}

const Segmenter& default_segmenter() {
  static const Segmenter segmenter(load_default_model(), 0);
  return segmenter;
}

bool skip_without_frame(benchmark::State& state) {
  if (!real_frame().color.empty()) return false;
  state.SkipWithError(("real recordings not found at " + kFrame.string() + "_color.jpg: skipped").c_str());
  return true;
}

void BM_RealFrameVotes_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  default_segmenter().votes(real_frame(), w);  // the Gabor kernels' spectra, made once
  for (auto _ : state) benchmark::DoNotOptimize(default_segmenter().votes(real_frame(), w));
  state.counters["nodes"] = static_cast<double>(default_segmenter().model().forest.node_count());
}
BENCHMARK(BM_RealFrameVotes_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameMask_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  default_segmenter().mask(real_frame(), w);
  for (auto _ : state) benchmark::DoNotOptimize(default_segmenter().mask(real_frame(), w));
}
BENCHMARK(BM_RealFrameMask_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// Live tracking's step (§3.4): the votes of the thesis's 0.2 m RoI around the hand the default
// model finds on the frame (the RoI of its mask), planes included.
void BM_RealFrameVotesRoi_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  const Frame& frame = real_frame();
  const cv::Mat labelled = default_segmenter().mask(frame, w) / 255 * 128;  // 128 = skin, as labels
  const auto roi = roi_from_mask(labelled, frame.depth, frame.intrinsics.fx);
  if (!roi) {
    state.SkipWithError("the default model finds no hand on the frame: no RoI");
    return;
  }
  default_segmenter().votes(frame, w, roi->rect);
  for (auto _ : state) benchmark::DoNotOptimize(default_segmenter().votes(frame, w, roi->rect));
  state.counters["roi_pixels"] = roi->rect.area();
}
BENCHMARK(BM_RealFrameVotesRoi_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// The segmenter's stages on the real frame: the planes alone.
void BM_RealFramePlanes_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  default_segmenter().prepare(real_frame(), w);
  for (auto _ : state) default_segmenter().prepare(real_frame(), w);
}
BENCHMARK(BM_RealFramePlanes_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace handseg::bench
