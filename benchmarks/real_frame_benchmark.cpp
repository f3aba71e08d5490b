// Per-frame speed on what users run: a real 640x480 Kinect frame of the NTU gesture data (from
// ../shared/data/ntu; skipped with a message when absent) and the installed default model, a
// forest of real size (60 trees, trained on real and generated frames), as recorded and behind a
// range filter; the color balance alone; and the same forest in cv::ml::RTrees on the frame's
// precomputed features.

#include <benchmark/benchmark.h>

#include <filesystem>

#include <opencv2/ml.hpp>

#include "handseg/features/color_constancy.hpp"
#include "handseg/features/depth_registration.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/pipeline/frame_changes.hpp"
#include "handseg/segment/roi.hpp"
#include "handseg/segment/segmenter.hpp"
#include "rtrees_of_forest.hpp"

namespace handseg::bench {
namespace {

const std::filesystem::path kFrame =
    std::filesystem::path(HANDSEG_SHARED_DATA) / "ntu" / "P04_G03_03";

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
  state.SkipWithError(
      ("real recordings not found at " + kFrame.string() + "_color.jpg: skipped").c_str());
  return true;
}

// One benchmark per path of the default model on the real frame, planes included: the exact
// votes, the exact (early-exit) mask, and the coarse-to-fine mask (SegmentRequest::exact) with
// its early exit at a risk (the default) and with the exact early exit.
void time_request(benchmark::State& state, const SegmentRequest& request,
                  const Frame& frame = real_frame()) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  default_segmenter().segment(frame, w, request);  // the Gabor kernels' spectra, made once
  for (auto _ : state) benchmark::DoNotOptimize(default_segmenter().segment(frame, w, request));
  state.counters["nodes"] = static_cast<double>(default_segmenter().model().forest.node_count());
}

// The frame behind a camera's range filter (`handseg evaluate --perturb range`): no depth farther
// than 0.3 m behind the nearest surfaces, so most of the frame has none, and the no-depth forest
// walks the background without depth that touches the hand (docs/model-format.md).
const Frame& range_filtered_frame() {
  static const Frame frame = [] {
    Frame f = real_frame();
    if (f.color.empty()) return f;
    f.color = f.color.clone();
    f.depth = f.depth.clone();
    perturb(f, Perturbation::Range);
    return f;
  }();
  return frame;
}

void BM_RealFrameVotesRangeFiltered_DefaultModel(benchmark::State& state) {
  time_request(state, {SegmentOutput::votes}, range_filtered_frame());
}
BENCHMARK(BM_RealFrameVotesRangeFiltered_DefaultModel)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RealFrameMaskRangeFiltered_DefaultModel(benchmark::State& state) {
  time_request(state, SegmentRequest().exactly(), range_filtered_frame());
}
BENCHMARK(BM_RealFrameMaskRangeFiltered_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameVotes_DefaultModel(benchmark::State& state) {
  time_request(state, {SegmentOutput::votes});
}
BENCHMARK(BM_RealFrameVotes_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same votes as the forests give them: no region dropped for its size, no no-depth vote for
// want of an anchor; against BM_RealFrameVotes_DefaultModel, what the two rules cost.
void BM_RealFrameVotesEveryRegion_DefaultModel(benchmark::State& state) {
  SegmentRequest request(SegmentOutput::votes);
  request.no_depth_anchor_cm2 = 0;
  request.min_hand_cm2 = 0;
  time_request(state, request);
}
BENCHMARK(BM_RealFrameVotesEveryRegion_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameMask_DefaultModel(benchmark::State& state) {
  time_request(state, SegmentRequest().exactly());
}
BENCHMARK(BM_RealFrameMask_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameMaskCoarseToFine_DefaultModel(benchmark::State& state) {
  time_request(state, SegmentRequest());
}
BENCHMARK(BM_RealFrameMaskCoarseToFine_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameMaskCoarseToFineExactExit_DefaultModel(benchmark::State& state) {
  SegmentRequest request;
  request.coarse.exit_risk = 0.0;
  time_request(state, request);
}
BENCHMARK(BM_RealFrameMaskCoarseToFineExactExit_DefaultModel)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Live tracking's step (§3.4): the thesis's 0.2 m RoI around the hand the default model finds
// on the frame (the RoI of its mask), planes included; the votes, and the coarse-to-fine mask.
void time_roi(benchmark::State& state, SegmentRequest request) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  const Frame& frame = real_frame();
  const cv::Mat labelled =
      default_segmenter().segment(frame, w) / 255 * 128;  // 128 = skin, as labels
  const auto roi = roi_from_mask(labelled, frame.depth, frame.intrinsics.fx);
  if (!roi) {
    state.SkipWithError("the default model finds no hand on the frame: no RoI");
    return;
  }
  request.roi = roi->rect;
  default_segmenter().segment(frame, w, request);
  for (auto _ : state) benchmark::DoNotOptimize(default_segmenter().segment(frame, w, request));
  state.counters["roi_pixels"] = roi->rect.area();
}

void BM_RealFrameVotesRoi_DefaultModel(benchmark::State& state) {
  time_roi(state, {SegmentOutput::votes});
}
BENCHMARK(BM_RealFrameVotesRoi_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFrameMaskCoarseToFineRoi_DefaultModel(benchmark::State& state) {
  time_roi(state, SegmentRequest());
}
BENCHMARK(BM_RealFrameMaskCoarseToFineRoi_DefaultModel)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The segmenter's stages on the real frame: the planes alone.
void BM_RealFramePlanes_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  Segmenter::Workspace w;
  default_segmenter().prepare(real_frame(), w);
  for (auto _ : state) default_segmenter().prepare(real_frame(), w);
}
BENCHMARK(BM_RealFramePlanes_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// The color balance of a model with color constancy (shades of gray, p 6), before its planes.
void BM_RealFrameColorBalance(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(balance_colors(real_frame().color, {}).data);
}
BENCHMARK(BM_RealFrameColorBalance)->Unit(benchmark::kMillisecond)->UseRealTime();

// The depth's offset against the color, which a model with a depth registration finds on every
// frame before its planes.
void BM_RealFrameDepthOffset(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  DepthOffsetScratch scratch;  // as a segmenter's workspace keeps it
  for (auto _ : state)
    benchmark::DoNotOptimize(estimate_depth_offset(real_frame(), kReferenceFocalPx, &scratch));
}
BENCHMARK(BM_RealFrameDepthOffset)->Unit(benchmark::kMillisecond)->UseRealTime();

// The trees alone on the frame's prepared planes: the tile walk (the default) against the
// lock-step walk on a forest of real size (docs/performance.md, "What bounds it").
void time_traversal(benchmark::State& state, const Segmenter& segmenter) {
  Segmenter::Workspace w;
  segmenter.prepare(real_frame(), w);
  segmenter.prepared_votes(real_frame(), w);
  for (auto _ : state) benchmark::DoNotOptimize(segmenter.prepared_votes(real_frame(), w).data);
}

void BM_RealFrameTraversal_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  time_traversal(state, default_segmenter());
}
BENCHMARK(BM_RealFrameTraversal_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

Model lock_step_default_model() {
  Model model = default_segmenter().model();
  model.forest.select_tile_walk(false);
  return model;
}

void BM_RealFrameTraversalLockStep_DefaultModel(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  static const Segmenter lock_step(lock_step_default_model(), 0);
  time_traversal(state, lock_step);
}
BENCHMARK(BM_RealFrameTraversalLockStep_DefaultModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// The real frame's valid pixels with all their features, row-major (made once, not timed), and
// the default model's forest as a cv::ml::RTrees (rtrees_of_forest.hpp): the two forests are
// the same trees, so the ratio is the traversal's alone, on a forest of real size.
struct PrecomputedRealFrame {
  cv::Mat rows;  // CV_32F, one row of the model's features per pixel of valid depth
  cv::Ptr<cv::ml::RTrees> rtrees;
  std::vector<std::uint8_t> votes;  // ours, for the agreement check
};
const PrecomputedRealFrame& precomputed_real_frame() {
  static const PrecomputedRealFrame p = [] {
    PrecomputedRealFrame out;
    const Model& model = default_segmenter().model();
    const Frame& frame = real_frame();
    const HandFeatures set = model.features.hand_features();
    std::vector<Pixel> pixels;
    for (int y = 0; y < frame.rows(); ++y)
      for (int x = 0; x < frame.cols(); ++x)
        if (is_valid_depth(frame.depth.at<std::uint16_t>(y, x))) pixels.emplace_back(x, y);
    PreparedFrame prepared;
    set.prepare(frame, set.planes_needed(model.selected), prepared);
    cv::Mat columns(static_cast<int>(model.selected.size()), static_cast<int>(pixels.size()),
                    CV_32F);
    HandFeatures::extract(prepared,
                          depth_probes_for_camera(set.descriptors(model.selected), frame.intrinsics,
                                                  model.features.reference_focal_px, "frame"),
                          pixels, columns.ptr<float>(0), pixels.size());
    cv::transpose(columns, out.rows);
    out.rtrees = rtrees_of_forest(model.forest);
    out.votes.resize(pixels.size());
    model.forest.votes_of_rows(out.rows.ptr<float>(0), pixels.size(), out.votes.data());
    return out;
  }();
  return p;
}

void BM_RealFramePrecomputed_handseg(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  const PrecomputedRealFrame& p = precomputed_real_frame();
  std::vector<std::uint8_t> votes(static_cast<std::size_t>(p.rows.rows));
  for (auto _ : state)
    default_segmenter().model().forest.votes_of_rows(p.rows.ptr<float>(0), votes.size(),
                                                     votes.data());
  state.counters["pixels"] = p.rows.rows;
}
BENCHMARK(BM_RealFramePrecomputed_handseg)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RealFramePrecomputed_OpenCvRTrees(benchmark::State& state) {
  if (skip_without_frame(state)) return;
  const PrecomputedRealFrame& p = precomputed_real_frame();
  cv::Mat predicted;
  for (auto _ : state) p.rtrees->predict(p.rows, predicted);
  // The same trees: RTrees's class is our [votes > T / 2] on every pixel.
  const int half = static_cast<int>(default_segmenter().model().forest.tree_count()) / 2;
  std::size_t agreeing = 0;
  for (int i = 0; i < predicted.rows; ++i)
    agreeing += (predicted.at<float>(i) > 0.5f) == (p.votes[static_cast<std::size_t>(i)] > half);
  state.counters["agreeing_percent"] =
      100.0 * static_cast<double>(agreeing) / std::max(1, predicted.rows);
  if (agreeing != static_cast<std::size_t>(predicted.rows))
    state.SkipWithError("RTrees's forest is not ours: classes differ");
}
BENCHMARK(BM_RealFramePrecomputed_OpenCvRTrees)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace handseg::bench
