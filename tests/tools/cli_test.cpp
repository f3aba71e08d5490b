// The handseg tool as a user runs it: good runs write what they promise, bad input fails with a
// clear message and a non-zero exit, and leaves no partial output behind.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "handseg/core/atomic_file.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/io/model_file.hpp"
#include "support/run_cli.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

using testing::has;
using testing::Outcome;
using testing::run;

class Cli : public testing::TrainedModelSuite {
 protected:
  static void SetUpTestSuite() { set_up("cli", 2, "--trees 6 --depth 10 --points 200"); }
};

TEST_F(Cli, HelpListsTheCommands) {
  const Outcome help = run("--help");
  EXPECT_EQ(help.status, 0);
  for (const char* c : {"demo", "train", "segment", "evaluate", "label", "generate", "features", "forest", "inspect"})
    EXPECT_TRUE(has(help.output, c)) << c;
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  const Outcome unknown = run("segment --frob 1");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_TRUE(has(unknown.output, "unknown option --frob"));
}

TEST_F(Cli, FeaturesMatchTheLibrary) {
  const auto frames = path("data/session000/frames");
  const Outcome r = run("features " + (frames / "000000_color.png").string() + " " + (frames / "000000_depth.png").string() +
                    " --pixels '10,10;50,40' --features 0,60,100,150");
  ASSERT_EQ(r.status, 0) << r.output;
  const Frame frame = read_frame(frames / "000000_color.png", frames / "000000_depth.png");
  const HandFeatures set = make_hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed({0, 60, 100, 150}), prepared);
  char expected[256];
  std::snprintf(expected, sizeof expected, "50,40,%.9g,%.9g,%.9g,", double(evaluate(prepared, set.descriptor(0), 50, 40)),
                double(evaluate(prepared, set.descriptor(60), 50, 40)), double(evaluate(prepared, set.descriptor(100), 50, 40)));
  EXPECT_TRUE(has(r.output, expected)) << r.output << "\nexpected " << expected;
  EXPECT_TRUE(has(r.output, "x,y,\"rgb[-1,-1].r\",\"lab[-1,1].l\""));
}

TEST_F(Cli, SegmentEvaluateInspectLabel) {
  const Outcome seg = run("segment " + path("m.model").string() + " " + path("data").string() + " --out " + path("seg").string() + " --quiet");
  ASSERT_EQ(seg.status, 0) << seg.output;
  for (const char* suffix : {"_votes.png", "_mask.png", "_overlay.png"})
    EXPECT_TRUE(fs::exists(path("seg") / (std::string("session001_000001") + suffix))) << suffix;
  const Outcome eval = run("evaluate " + path("m.model").string() + " " + path("data").string() + " --out " + path("eval").string() + " --quiet");
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_TRUE(has(eval.output, "chosen F1"));
  for (const char* f : {"thresholds.csv", "images.csv", "f1.png", "importance.png"}) EXPECT_TRUE(fs::exists(path("eval") / f)) << f;
  const Outcome inspect = run("inspect " + path("m.model").string());
  EXPECT_EQ(inspect.status, 0);
  EXPECT_TRUE(has(inspect.output, "6 trees"));
  const Outcome label = run("label " + path("data/session000").string() + " --quiet");
  ASSERT_EQ(label.status, 0) << label.output;
  EXPECT_TRUE(has(label.output, "agreement with the existing masks"));
  EXPECT_TRUE(fs::exists(path("data/session000/frames/000001_label.png")));
  EXPECT_TRUE(fs::exists(path("data/session000/review/000001_review.png")));
}

TEST_F(Cli, BadInputFailsClearlyAndWritesNothing) {
  const auto frames = path("data/session000/frames");
  // Missing files.
  Outcome r = run("features " + path("nope.png").string() + " " + (frames / "000000_depth.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "nope.png: the color file does not exist"));
  // Wrong image type: a color image given as depth.
  r = run("features " + (frames / "000000_color.png").string() + " " + (frames / "000000_color.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "16-bit"));
  // Size mismatch.
  write_image_atomically(path("small_depth.png"), cv::Mat(10, 10, CV_16U, cv::Scalar(800)));
  r = run("features " + (frames / "000000_color.png").string() + " " + path("small_depth.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "96x72 but depth is 10x10"));
  // A pixel outside.
  r = run("features " + (frames / "000000_color.png").string() + " " + (frames / "000000_depth.png").string() + " --pixels 500,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "outside"));
  // A corrupt model: no output folder appears.
  std::ofstream(path("bad.model")) << "not a model";
  r = run("segment " + path("bad.model").string() + " " + path("data").string() + " --out " + path("never").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "not a handseg model file"));
  EXPECT_FALSE(fs::exists(path("never")));
  // A missing input among several: nothing written.
  r = run("segment " + path("m.model").string() + " " + (frames / "000000_color.png").string() + " " + path("missing_depth.png").string() +
          " --out " + path("never2").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "missing_depth.png"));
  EXPECT_FALSE(fs::exists(path("never2")));
  // A tabular model where a frame model is needed, and the other way round.
  std::ofstream(path("t.csv")) << "a,b,label\n1,2,0\n3,4,1\n5,6,0\n7,8,1\n";
  ASSERT_EQ(run("forest train " + path("t.csv").string() + " --labels label --model " + path("t.model").string() + " --trees 2 --quiet").status, 0);
  r = run("segment " + path("t.model").string() + " " + path("data").string() + " --out " + path("never3").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "tabular"));
  r = run("forest predict " + path("m.model").string() + " " + path("t.csv").string() + " --out " + path("v.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(path("v.csv")));
  // A data set that is not one.
  fs::create_directories(path("not_a_dataset") / "empty");
  r = run("train " + path("not_a_dataset").string() + " --model " + path("x.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "no session"));
  EXPECT_FALSE(fs::exists(path("x.model")));
}

TEST_F(Cli, TabularForestRoundTrip) {
  std::ofstream csv(path("xor.csv"));
  csv << "x0,x1,noise,label\n";
  for (int i = 0; i < 400; ++i) {
    const int a = i % 2, b = (i / 2) % 2;
    csv << a << "," << b << "," << (i * 37) % 11 << "," << (a ^ b) << "\n";
  }
  csv.close();
  Outcome r = run("forest train " + path("xor.csv").string() + " --labels label --model " + path("xor.model").string() + " --trees 10 --importance --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("forest predict " + path("xor.model").string() + " " + path("xor.csv").string() + " --out " + path("votes.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream votes(path("votes.csv"));
  std::string line;
  std::getline(votes, line);
  EXPECT_EQ(line, "votes");
  int row = 0, correct = 0;
  while (std::getline(votes, line)) {
    const int a = row % 2, b = (row / 2) % 2;
    correct += (std::stoi(line) > 5) == ((a ^ b) == 1);
    ++row;
  }
  EXPECT_EQ(row, 400);
  EXPECT_EQ(correct, 400);
  r = run("forest importance " + path("xor.model").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(has(r.output, "\"noise\""));
  // Bad data: a NaN, and labels that are not 0/1.
  std::ofstream(path("nan.csv")) << "a,label\n1,0\nnan,1\n";
  r = run("forest train " + path("nan.csv").string() + " --labels label --model " + path("n.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "finite"));
  std::ofstream(path("labels.csv")) << "a,label\n1,0\n2,3\n";
  r = run("forest train " + path("labels.csv").string() + " --labels label --model " + path("n.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "not 0 or 1"));
  EXPECT_FALSE(fs::exists(path("n.model")));
}

// Real recordings: the pipeline runs on real Kinect frames (skipped when the data is absent).
TEST_F(Cli, SegmentsRealRecordings) {
  const fs::path ntu = fs::path(HANDSEG_SHARED_DATA) / "ntu";
  if (!fs::exists(ntu / "P01_G01_01_color.jpg")) GTEST_SKIP() << "real recordings not found in " << ntu << ": skipped";
  const Outcome r = run("segment " + path("m.model").string() + " " + (ntu / "P01_G01_01_color.jpg").string() + " " +
                    (ntu / "P01_G01_01_depth.png").string() + " --out " + path("real").string() + " --focal 529 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const cv::Mat mask = cv::imread((path("real") / "P01_G01_01_color_mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.size(), cv::Size(640, 480));
}

}  // namespace
}  // namespace handseg
