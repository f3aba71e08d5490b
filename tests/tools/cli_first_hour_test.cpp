// What a new user mistypes or forgets, answered in the tool's own words: the error alone with
// the closest name, a missing input named as missing, a threshold the model cannot reach, a
// session without its camera file; and the robustness report and augmented training options.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "handseg/features/depth_registration.hpp"
#include "handseg/pipeline/evaluate_model.hpp"
#include "support/run_cli.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

using testing::has;
using testing::Outcome;
using testing::run;

class CliFirstHour : public testing::TrainedModelSuite {
 protected:
  static void SetUpTestSuite() { set_up("cli-first-hour", 2, "--trees 6 --depth 10 --points 200"); }
};

TEST_F(CliFirstHour, AMistypedOptionOrCommandSaysTheClosestNameAndNoUsageText) {
  const Outcome option = run("segment " + model() + " " + path("data").string() + " --out " +
                             path("o").string() + " --focall 525");
  EXPECT_EQ(option.status, 2);
  EXPECT_TRUE(has(option.output, "unknown option --focall (did you mean --focal?)"))
      << option.output;
  EXPECT_FALSE(has(option.output, "Usage:"))
      << "the error is not buried under the help text: " << option.output;
  const Outcome command = run("segmnt frames/");
  EXPECT_EQ(command.status, 2);
  EXPECT_TRUE(has(command.output, "unknown command 'segmnt' (did you mean segment?)"))
      << command.output;
  const Outcome far = run("segment --zzzzzzzz 1");
  EXPECT_FALSE(has(far.output, "did you mean")) << "no guess for a name like none: " << far.output;
}

TEST_F(CliFirstHour, AMissingInputIsNamedAsMissing) {
  const Outcome o =
      run("segment " + model() + " " + path("nope_dir").string() + " --out " + path("o").string());
  EXPECT_EQ(o.status, 1);
  EXPECT_TRUE(has(o.output, "nope_dir: no such file or folder")) << o.output;
}

TEST_F(CliFirstHour, AThresholdTheModelCannotReachIsRefused) {
  const Outcome o = run("segment " + model() + " " + path("data").string() + " --out " +
                        path("o").string() + " --threshold 99");
  EXPECT_EQ(o.status, 2);
  EXPECT_TRUE(has(o.output, "--threshold 99: the model has 6 trees; give 0 to 5")) << o.output;
}

TEST_F(CliFirstHour, AnUnknownGroundTruthIsRefusedWithTheNamesByTrainAndEvaluate) {
  const std::string data = path("data").string();
  for (const std::string& command :
       {"train " + data + " --model " + path("g.model").string() + " --trees 2",
        "evaluate " + model() + " " + data + " --out " + path("o").string()}) {
    const Outcome o = run(command + " --ground-truth masks");
    EXPECT_EQ(o.status, 2) << command << ": " << o.output;
    EXPECT_TRUE(
        has(o.output, "--ground-truth: ground truth 'masks' is unknown (use mask or label)"))
        << command << ": " << o.output;
  }
  EXPECT_EQ(ground_truth_named(ground_truth_name(GroundTruth::Label)), GroundTruth::Label);
  EXPECT_EQ(ground_truth_named("mask"), GroundTruth::Mask);
}

TEST_F(CliFirstHour, ABadFeatureChoiceIsRefusedWithTheItemThatIsWrong) {
  const std::string train =
      "train " + path("data").string() + " --model " + path("f.model").string() + " --trees 2 ";
  const Outcome backwards = run(train + "--features 0-26,9-3");
  EXPECT_EQ(backwards.status, 2) << backwards.output;
  EXPECT_TRUE(has(backwards.output, "--features: feature range '9-3' runs backwards"))
      << backwards.output;
  const Outcome subset = run(train + "--features subset:sixty");
  EXPECT_EQ(subset.status, 2) << subset.output;
  EXPECT_TRUE(has(subset.output, "--features subset:sixty: give subset:N")) << subset.output;
  const Outcome twice = run(train + "--features color,0");
  EXPECT_EQ(twice.status, 1) << twice.output;
  EXPECT_TRUE(has(twice.output, "chooses feature 0 (rgb[-1,-1].r) twice")) << twice.output;
  EXPECT_FALSE(fs::exists(path("f.model"))) << "no model is written from a bad choice";
}

TEST_F(CliFirstHour, ANoDepthSubsetNeedsTheNoDepthForestAndACount) {
  const std::string train =
      "train " + path("data").string() + " --model " + path("n.model").string() + " --trees 2 ";
  const Outcome alone = run(train + "--no-depth-subset 10");
  EXPECT_EQ(alone.status, 2) << alone.output;
  EXPECT_TRUE(has(alone.output,
                  "--no-depth-subset 10: it sizes the no-depth forest; give "
                  "--no-depth-forest too"))
      << alone.output;
  const Outcome zero = run(train + "--no-depth-forest --no-depth-subset 0");
  EXPECT_EQ(zero.status, 2) << zero.output;
  EXPECT_TRUE(has(zero.output, "--no-depth-subset 0: give the number of color and texture"))
      << zero.output;
  EXPECT_FALSE(fs::exists(path("n.model"))) << "no model is written from a bad option";
}

TEST_F(CliFirstHour, AColorSmoothingOutsideItsRangeIsRefused) {
  const std::string train =
      "train " + path("data").string() + " --model " + path("s.model").string() + " --trees 2 ";
  for (const std::string sigma : {"20", "-1"}) {
    const Outcome o = run(train + "--smooth-colors " + sigma);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_TRUE(has(o.output, "--smooth-colors " + sigma + ": give a sigma of 0 (none) to 16 px"))
        << o.output;
  }
  EXPECT_FALSE(fs::exists(path("s.model")));
}

TEST_F(CliFirstHour, ANegativeNoDepthAnchorOrLeastHandIsRefusedByEveryCommandThatSegments) {
  const std::string data = path("data").string(), out = path("o").string();
  for (const std::string& command : {"segment " + model() + " " + data + " --out " + out,
                                     "evaluate " + model() + " " + data + " --out " + out,
                                     "live " + model() + " --folder " + data + " --no-display"}) {
    const Outcome o = run(command + " --no-depth-anchor -3");
    EXPECT_EQ(o.status, 2) << command << ": " << o.output;
    EXPECT_TRUE(has(o.output, "--no-depth-anchor -3: give 0")) << command << ": " << o.output;
    const Outcome hand = run(command + " --min-hand -1");
    EXPECT_EQ(hand.status, 2) << command << ": " << hand.output;
    EXPECT_TRUE(has(hand.output, "--min-hand -1: give 0 (every region) or more cm2"))
        << command << ": " << hand.output;
  }
}

TEST_F(CliFirstHour, ASessionWithoutItsCameraFileIsAnErrorOrTakesFocal) {
  const testing::TemporaryFolder folder("cli-no-camera");
  const fs::path session = folder.path() / "session";
  fs::create_directories(session);
  fs::copy(path("data/session000/frames"), session / "frames", fs::copy_options::recursive);
  const Outcome without = run("segment " + model() + " " + session.string() + " --out " +
                              (folder.path() / "a").string());
  EXPECT_EQ(without.status, 1);
  EXPECT_TRUE(has(without.output, "camera.yml: the session's camera file is missing"))
      << without.output;
  const Outcome with = run("segment " + model() + " " + session.string() + " --out " +
                           (folder.path() / "b").string() + " --focal 105");
  EXPECT_EQ(with.status, 0) << with.output;
  EXPECT_TRUE(has(with.output, "segmented 2 frames"))
      << "the session's frames, not its reference: " << with.output;
  const Outcome live =
      run("live " + model() + " --folder " + session.string() + " --focal 105 --no-display --out " +
          (folder.path() / "c").string() + " --quiet");
  EXPECT_EQ(live.status, 0) << live.output;
  EXPECT_TRUE(has(live.output, "2 frames in")) << live.output;
  // The fast path's early exit is the user's to choose, within its range.
  const Outcome risky =
      run("live " + model() + " --folder " + session.string() + " --focal 105 --no-display --out " +
          (folder.path() / "d").string() + " --quiet --exit-risk 0.5");
  EXPECT_EQ(risky.status, 1) << risky.output;
  EXPECT_TRUE(has(risky.output, "early exit's risk is 0.5")) << risky.output;
}

TEST_F(CliFirstHour, EvaluateWithPerturbationsWritesARobustnessReport) {
  const fs::path out = path("robust");
  const Outcome o = run("evaluate " + model() + " " + path("data").string() + " --out " +
                        out.string() + " --perturb dark,shift --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "| dark |")) << o.output;
  EXPECT_TRUE(fs::exists(out / "robustness.png"));
  EXPECT_TRUE(fs::exists(out / "perturb-shift" / "thresholds.csv"));
  std::ifstream csv(out / "robustness.csv");
  std::string header, none, dark, shift, extra;
  std::getline(csv, header);
  std::getline(csv, none);
  std::getline(csv, dark);
  std::getline(csv, shift);
  EXPECT_EQ(none.rfind("none,", 0), 0u) << none;
  EXPECT_EQ(dark.rfind("dark,", 0), 0u) << dark;
  EXPECT_EQ(shift.rfind("shift,", 0), 0u) << shift;
  EXPECT_FALSE(std::getline(csv, extra)) << "one row per change";
  const Outcome unknown = run("evaluate " + model() + " " + path("data").string() + " --out " +
                              out.string() + " --perturb darkk");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_TRUE(has(unknown.output, "perturbation 'darkk' is unknown")) << unknown.output;
}

TEST_F(CliFirstHour, EvaluateTakesAnInstalledModelsName) {
  const Outcome o = run("evaluate realtime " + path("data").string() + " --out " +
                        path("rt").string() + " --max-images 1 --quiet");
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "1 images of")) << o.output;
}

TEST_F(CliFirstHour, TrainWithAugmentationSaysSoInTheModel) {
  const fs::path m = path("augmented.model");
  const Outcome o = run("train " + path("data").string() + " --model " + m.string() +
                        " --trees 4 --depth 8 --points 100 --augment 1 --augment-changes "
                        "photometric,depth-gaps,mirror,geometric --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  const Outcome inspected = run("inspect " + m.string());
  EXPECT_TRUE(has(inspected.output,
                  "1 augmented copies per image (seed 1: photometric depth-gaps mirror geometric)"))
      << inspected.output;
  const Outcome bad =
      run("train " + path("data").string() + " --model " + m.string() + " --augment-changes light");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(has(bad.output,
                  "'light' is unknown (use photometric, white-balance, sensor, depth-gaps, "
                  "misregistration, depth-noise, edge-holes, min-range, range-filter, "
                  "low-light, mirror, geometric)"))
      << bad.output;
}

TEST_F(CliFirstHour, TrainWithColorConstancySaysSoInTheModel) {
  const fs::path m = path("balanced.model");
  const Outcome o = run("train " + path("data").string() + " --model " + m.string() +
                        " --trees 4 --depth 8 --points 100 --color-constancy shades-of-gray=2 "
                        "--quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  const Outcome inspected = run("inspect " + m.string());
  EXPECT_TRUE(has(inspected.output, "handseg model, format version 7")) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "colors balanced per frame: shades of gray, p 2.0"))
      << inspected.output;
  for (const std::string bad : {"shades-of-gray=0.5", "shades-of-gray=x", "grey"}) {
    const Outcome refused = run("train " + path("data").string() + " --model " + m.string() +
                                " --color-constancy " + bad);
    EXPECT_EQ(refused.status, 2) << bad;
    EXPECT_TRUE(has(refused.output, "--color-constancy " + bad + ":")) << refused.output;
  }
}

// A depth model keeps its training frames' depth registration and says so; --no-depth-registration
// keeps none, and register adds it later; evaluate --as-registered scores the depth as it comes,
// which on depth moved 4 px (--perturb shift) scores otherwise than the depth moved back; live
// warns of depth further off.
TEST_F(CliFirstHour, TrainingKeepsTheDepthRegistrationUnlessToldNot) {
  const std::string data = path("registered").string();
  ASSERT_EQ(
      run("generate " + data + " --sessions 4 --frames 4 --size 320x240 --seed 5 --quiet").status,
      0);
  const std::string kept = path("kept.model").string(), none = path("none.model").string();
  const Outcome train = run("train " + data + " --model " + kept + " --trees 4 --depth 8");
  ASSERT_EQ(train.status, 0) << train.output;
  EXPECT_TRUE(has(train.output, "depth registration of ")) << train.output;
  EXPECT_FALSE(has(train.output, "no depth registration")) << train.output;
  EXPECT_TRUE(has(run("inspect " + kept).output, "depth registration: the training frames"));
  ASSERT_EQ(run("train " + data + " --model " + none +
                " --trees 4 --depth 8 --no-depth-registration --quiet")
                .status,
            0);
  const Outcome plain = run("inspect " + none);
  EXPECT_FALSE(has(plain.output, "depth registration")) << plain.output;
  // register adds it to a model trained without it: the same as training with it.
  const std::string added = path("added.model").string();
  const Outcome registered = run("register " + none + " " + data + " --model " + added);
  ASSERT_EQ(registered.status, 0) << registered.output;
  const std::string line = "depth registration: the training frames";
  const Outcome a = run("inspect " + added), k = run("inspect " + kept);
  ASSERT_TRUE(has(a.output, line)) << a.output;
  EXPECT_EQ(a.output.substr(a.output.find(line), 120), k.output.substr(k.output.find(line), 120));
  const Outcome few = run("register " + none + " " + (fs::path(data) / "session000").string() +
                          " --model " + path("few.model").string());
  EXPECT_EQ(few.status, 1) << few.output;
  EXPECT_TRUE(has(few.output, "of 4 frames could be told (10 needed)")) << few.output;
  EXPECT_FALSE(fs::exists(path("few.model")));
  const Outcome not_a_model = run("register " + data + " " + data + " --model " + added);
  EXPECT_EQ(not_a_model.status, 2) << not_a_model.output;
  EXPECT_TRUE(has(not_a_model.output, "is not a model file")) << not_a_model.output;
  auto shifted_f1 = [&](const std::string& extra) {
    const Outcome o = run("evaluate " + kept + " " + data + " --out " + path("ev").string() +
                          " --perturb shift --quiet" + extra);
    EXPECT_EQ(o.status, 0) << o.output;
    std::ifstream in(path("ev") / "robustness.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(shifted_f1(""), shifted_f1(" --as-registered"));
  // live says so when a camera's depth lies further off: a session of its frames moved 6 px.
  const fs::path session = path("registered") / "session000", moved = path("moved");
  fs::copy(session, moved, fs::copy_options::recursive);
  for (const auto& f : fs::directory_iterator(moved / "frames")) {
    const std::string name = f.path().string();
    if (name.size() < 10 || name.compare(name.size() - 10, 10, "_depth.png") != 0) continue;
    const cv::Mat depth = cv::imread(name, cv::IMREAD_UNCHANGED);
    ASSERT_TRUE(cv::imwrite(name, shifted_depth(depth, {6, 0})));
  }
  const Outcome live =
      run("live " + kept + " --folder " + moved.string() + " --out " + path("live").string());
  EXPECT_EQ(live.status, 0) << live.output;
  EXPECT_TRUE(has(live.output, "frame 0: the depth lies further off the color")) << live.output;
  const Outcome recorded =
      run("live " + kept + " --folder " + session.string() + " --out " + path("live").string());
  EXPECT_FALSE(has(recorded.output, "the depth lies further off")) << recorded.output;
}

}  // namespace
}  // namespace handseg
