// Feature extraction speed: preparing all planes of a VGA frame, bulk extraction of 2000 points
// x 229 features (training), and lazy per-pixel evaluation (tree traversal).

#include <benchmark/benchmark.h>

#include "benchmark_data.hpp"
#include "features/complex_dft.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg::bench {
namespace {

// One inverse complex transform of (width, height), as the Gabor bank runs 24 a frame: this
// build's ComplexDft (FFTW or OpenCV) against cv::dft, on one core. A 640x480 frame is
// transformed at ComplexDft::fast_size(670 x 510).
void BM_InverseDft(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const ComplexDft dft(size);
  cv::Mat in(dft.spectrum_size(), CV_32FC2), out, scratch;
  cv::randu(in, -1.0, 1.0);
  for (auto _ : state) dft.inverse(in, out, scratch);
  state.SetLabel(ComplexDft::backend());
}
BENCHMARK(BM_InverseDft)
    ->Args({672, 512})
    ->Args({720, 512})
    ->Args({675, 512})
    ->Args({640, 512})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_InverseDft_OpenCv(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat in(size, CV_32FC2), out;
  cv::randu(in, -1.0, 1.0);
  for (auto _ : state) cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT | cv::DFT_INVERSE);
}
BENCHMARK(BM_InverseDft_OpenCv)
    ->Args({720, 512})
    ->Args({675, 512})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PrepareAllPlanes(benchmark::State& state) {
  const Frame frame = vga_frame();
  const HandFeatures set = make_hand_features();
  const PlaneMask all = set.planes_needed(set.all());
  PreparedFrame prepared;
  // The first frame also computes the Gabor kernels' spectra, kept for the next frames.
  set.prepare(frame, all, prepared, static_cast<int>(state.range(0)));
  for (auto _ : state) set.prepare(frame, all, prepared, static_cast<int>(state.range(0)));
  state.SetItemsProcessed(state.iterations() * 640 * 480);
  state.counters["planes"] = static_cast<double>(all.count());
}
BENCHMARK(BM_PrepareAllPlanes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The HSV and CIELAB planes of a VGA frame on one thread, through the workspace's caches of
// converted colors (kept from frame to frame, as in a live loop): 0 the noise frame above, where
// nearly every pixel has a color of its own (no cache helps), 1 a generated desk scene.
void BM_ColorPlanesHsvLab(benchmark::State& state) {
  const Frame frame = state.range(0) == 0
                          ? vga_frame()
                          : generate_session(SceneParameters(), 1, 999).frames[0].frame;
  PlaneMask needed;
  for (std::uint16_t c = 0; c < 3; ++c) needed.set(plane::hsv + c).set(plane::lab + c);
  PreparedFrame prepared;
  const ColorPatch<HsvSpace> hsv;
  const ColorPatch<LabSpace> lab;
  for (auto _ : state) {
    hsv.prepare(frame, needed, prepared, 1);
    lab.prepare(frame, needed, prepared, 1);
    benchmark::DoNotOptimize(prepared.planes[plane::lab].data);
  }
}
BENCHMARK(BM_ColorPlanesHsvLab)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BulkExtract2000x229(benchmark::State& state) {
  const Frame frame = vga_frame();
  const HandFeatures set = make_hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(set.all()), prepared);
  Random random(1);
  std::vector<Pixel> pixels;
  for (int i = 0; i < 2000; ++i)
    pixels.emplace_back(static_cast<int>(random.below(640)), static_cast<int>(random.below(480)));
  const auto descriptors = set.descriptors(set.all());
  std::vector<float> values(descriptors.size() * pixels.size());
  for (auto _ : state) {
    HandFeatures::extract(prepared, descriptors, pixels, values.data(), pixels.size());
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(state.iterations() * 2000 * 229);
}
BENCHMARK(BM_BulkExtract2000x229)->Unit(benchmark::kMicrosecond);

void BM_LazyEvaluate(benchmark::State& state) {
  const Frame frame = vga_frame();
  const HandFeatures set = make_hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(set.all()), prepared);
  const auto descriptors = set.descriptors(set.all());
  Random random(2);
  std::vector<std::pair<int, int>> queries;
  for (int i = 0; i < 4096; ++i)
    queries.emplace_back(static_cast<int>(random.below(640 * 480)),
                         static_cast<int>(random.below(229)));
  float sink = 0;
  for (auto _ : state)
    for (const auto& [p, f] : queries)
      sink += evaluate(prepared, descriptors[static_cast<std::size_t>(f)], p % 640, p / 640);
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * 4096);
}
BENCHMARK(BM_LazyEvaluate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace handseg::bench
