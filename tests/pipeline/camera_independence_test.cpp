// Models work at cameras and resolutions other than their training's: depth probes are applied at
// each frame's own focal length (§3.2.2 (3.19), docs/features.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "handseg/pipeline/evaluate_model.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/synth/scene.hpp"
#include "support/generated_sessions.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

std::vector<Session> generated(const std::filesystem::path& folder, int cols, int rows,
                               std::uint64_t first_seed, int sessions) {
  testing::write_generated_sessions(folder, sessions, 3, first_seed, cols, rows);
  return open_dataset(folder);
}

// The best mean F1 over thresholds: what the votes can give, apart from how well the few
// training frames chose the threshold.
double best_mean_f1(const Model& model, const std::vector<Session>& sessions) {
  const Evaluation e = evaluate_model(Segmenter(model, 2), sessions, EvaluationOptions{});
  const auto f1 = e.plain.mean_f1();
  return *std::max_element(f1.begin(), f1.end());
}

}  // namespace

// The same scenes rendered at 320x240 (focal length 262.5 px) and 640x480 (525 px): a depth model
// trained on the small frames segments the large ones as well as one trained on the large ones.
TEST(CameraIndependence, AModelTrainedAt320x240SegmentsAt640x480) {
#ifdef HANDSEG_SANITIZED
  GTEST_SKIP() << "rendering and training at 640x480 take minutes under the sanitizers: this test "
                  "runs in the optimised build";
#endif
  testing::TemporaryFolder dir("camera_independence");
  const auto small = generated(dir.path() / "train320", 320, 240, 40, 4);
  const auto large = generated(dir.path() / "train640", 640, 480, 40, 4);
  const auto unseen = generated(dir.path() / "test640", 640, 480, 90, 2);
  ASSERT_EQ(small[0].intrinsics.fx, 262.5);
  ASSERT_EQ(large[0].intrinsics.fx, 525.0);
  ModelTrainingOptions o;
  o.features = FeatureChoice::depth();
  o.forest.trees = 20;
  o.forest.threads = 2;
  o.points.skin = o.points.non_skin = 800;
  o.choose_threshold = false;
  const Model from_small = train_model(small, o);
  const Model from_large = train_model(large, o);
  EXPECT_EQ(from_small.features.reference_focal_px, 525.0);
  const double f1_small = best_mean_f1(from_small, unseen);
  const double f1_large = best_mean_f1(from_large, unseen);
  EXPECT_GT(f1_large, 0.85) << "a test that can fail: the model trained at 640x480 segments";
  EXPECT_NEAR(f1_small, f1_large, 0.01)
      << "trained at 320x240: " << f1_small << ", at 640x480: " << f1_large;
  // A model tied to its training camera, as before the probes were scaled: trained at 262.5 px
  // without scaling and applied unscaled at 525 px, its probes reach half as far, and it fails.
  ModelTrainingOptions tied = o;
  tied.reference_focal_px = 262.5;
  Model unscaled = train_model(small, tied);
  unscaled.features.reference_focal_px = 525.0;
  const double f1_unscaled = best_mean_f1(unscaled, unseen);
  EXPECT_LT(f1_unscaled, f1_large - 0.05);
  std::printf("best mean F1 at 640x480: trained at 320x240 %.4f, at 640x480 %.4f, unscaled %.4f\n",
              f1_small, f1_large, f1_unscaled);
  // Frames without a focal length are refused by a model that reads depth.
  Frame frame = unseen[0].read_frame(unseen[0].frames[0]);
  frame.intrinsics = Intrinsics{};
  Segmenter::Workspace w;
  try {
    Segmenter(from_small, 1)
        .segment(frame, w, SegmentRequest(SegmentOutput::votes).named("test.png"));
    ADD_FAILURE() << "a frame of unknown focal length was segmented by a depth model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("test.png: the camera's focal length is unknown"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace handseg
