// The handseg tool as a user runs it: good runs write what they promise, bad input fails with a
// clear message and a non-zero exit, and leaves no partial output behind.

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "handseg/core/atomic_file.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/labeling/nearest_labeling.hpp"
#include "support/run_cli.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

using testing::has;
using testing::Outcome;
using testing::run;

// A .npy file of `rows` x `cols` values, v(r, c), as float32 in C order or float64 in Fortran
// order.
void write_npy(const fs::path& path, std::size_t rows, std::size_t cols, bool float64_fortran,
               const std::function<double(std::size_t, std::size_t)>& v) {
  std::string header = std::string("{'descr': '") + (float64_fortran ? "<f8" : "<f4") +
                       "', 'fortran_order': " + (float64_fortran ? "True" : "False") +
                       ", 'shape': (" + std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(header.size() & 0xFF);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  for (std::size_t i = 0; i < rows * cols; ++i) {
    const std::size_t r = float64_fortran ? i % rows : i / cols,
                      c = float64_fortran ? i / rows : i % cols;
    if (float64_fortran) {
      const double d = v(r, c);
      bytes.append(reinterpret_cast<const char*>(&d), 8);
    } else {
      const float f = static_cast<float>(v(r, c));
      bytes.append(reinterpret_cast<const char*>(&f), 4);
    }
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

// The votes a `forest predict --out V.npy` wrote: the bytes after the 64-byte-aligned header.
std::vector<int> read_votes_npy(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header =
      10 + static_cast<unsigned char>(bytes.at(8)) + (static_cast<unsigned char>(bytes.at(9)) << 8);
  std::vector<int> votes;
  for (std::size_t i = header; i < bytes.size(); ++i)
    votes.push_back(static_cast<unsigned char>(bytes[i]));
  return votes;
}

class Cli : public testing::TrainedModelSuite {
 protected:
  static void SetUpTestSuite() { set_up("cli", 2, "--trees 6 --depth 10 --points 200"); }
};

TEST_F(Cli, HelpListsTheCommands) {
  const Outcome help = run("--help");
  EXPECT_EQ(help.status, 0);
  for (const char* c : {"demo", "train", "segment", "evaluate", "label", "generate", "features",
                        "forest", "inspect"})
    EXPECT_TRUE(has(help.output, c)) << c;
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  const Outcome unknown = run("segment --frob 1");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_TRUE(has(unknown.output, "unknown option --frob"));
}

// `handseg` runs the commands on tables and model files itself and starts handseg-images beside
// it for the others (their outcome, and their exit status, are handseg-images'); a copy without
// it still runs the first kind and names what is missing for the second.
TEST_F(Cli, CommandsOnImagesRunInTheImageToolBesideIt) {
  const Outcome segmented = run("segment " + model() + " " + path("no-such-folder").string() +
                                " --out " + path("s").string());
  EXPECT_EQ(segmented.status, 1) << segmented.output;
  EXPECT_TRUE(has(segmented.output, "no-such-folder")) << segmented.output;  // segment's own error
  EXPECT_FALSE(has(segmented.output, "cannot be started")) << segmented.output;
  const testing::TemporaryFolder alone("cli-alone");
  const fs::path copy = alone.path() / "handseg";
  fs::copy_file(HANDSEG_CLI, copy);
  const Outcome inspected = run("inspect " + model(), copy.string());
  EXPECT_EQ(inspected.status, 0) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "forest: 6 trees")) << inspected.output;
  const Outcome generated = run("generate " + (alone.path() / "out").string(), copy.string());
  EXPECT_EQ(generated.status, 1);
  EXPECT_TRUE(has(generated.output, "handseg-images")) << generated.output;
  EXPECT_TRUE(has(generated.output, "cannot be started")) << generated.output;
  EXPECT_FALSE(fs::exists(alone.path() / "out"));
}

TEST_F(Cli, FeaturesMatchTheLibrary) {
  const auto frames = path("data/session000/frames");
  const Outcome r = run("features " + (frames / "000000_color.png").string() + " " +
                        (frames / "000000_depth.png").string() +
                        " --pixels '10,10;50,40' --features 0,60,100,150");
  ASSERT_EQ(r.status, 0) << r.output;
  const Frame frame = read_frame(frames / "000000_color.png", frames / "000000_depth.png");
  const HandFeatures set = make_hand_features();
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed({0, 60, 100, 150}), prepared);
  char expected[256];
  std::snprintf(expected, sizeof expected, "50,40,%.9g,%.9g,%.9g,",
                double(evaluate(prepared, set.descriptor(0), 50, 40)),
                double(evaluate(prepared, set.descriptor(60), 50, 40)),
                double(evaluate(prepared, set.descriptor(100), 50, 40)));
  EXPECT_TRUE(has(r.output, expected)) << r.output << "\nexpected " << expected;
  EXPECT_TRUE(has(r.output, "x,y,\"rgb[-1,-1].r\",\"lab[-1,1].l\""));
  // With --focal, depth probes at that focal length, as the segmenter applies them.
  const Outcome scaled = run("features " + (frames / "000000_color.png").string() + " " +
                             (frames / "000000_depth.png").string() +
                             " --pixels '50,40' --features 130,140 --focal 262.5");
  ASSERT_EQ(scaled.status, 0) << scaled.output;
  const auto at_half = depth_probes_for_camera(set.descriptors({130, 140}),
                                               Intrinsics::with_focal_length(262.5), 525.0, "f");
  std::snprintf(expected, sizeof expected, "50,40,%.9g,%.9g",
                double(evaluate(prepared, at_half[0], 50, 40)),
                double(evaluate(prepared, at_half[1], 50, 40)));
  EXPECT_TRUE(has(scaled.output, expected)) << scaled.output << "\nexpected " << expected;
}

TEST_F(Cli, SegmentEvaluateInspectLabel) {
  const Outcome seg = run("segment " + path("m.model").string() + " " + path("data").string() +
                          " --out " + path("seg").string() + " --quiet");
  ASSERT_EQ(seg.status, 0) << seg.output;
  for (const char* suffix : {"_votes.png", "_mask.png", "_overlay.png"})
    EXPECT_TRUE(fs::exists(path("seg") / (std::string("session001_000001") + suffix))) << suffix;
  const Outcome eval = run("evaluate " + path("m.model").string() + " " + path("data").string() +
                           " --out " + path("eval").string() + " --quiet");
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_TRUE(has(eval.output, "chosen F1"));
  for (const char* f : {"thresholds.csv", "images.csv", "f1.png", "importance.png"})
    EXPECT_TRUE(fs::exists(path("eval") / f)) << f;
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
  Outcome r = run("features " + path("nope.png").string() + " " +
                  (frames / "000000_depth.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "nope.png: the color file does not exist"));
  // Wrong image type: a color image given as depth.
  r = run("features " + (frames / "000000_color.png").string() + " " +
          (frames / "000000_color.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "16-bit"));
  // Size mismatch.
  write_image_atomically(path("small_depth.png"), cv::Mat(10, 10, CV_16U, cv::Scalar(800)));
  r = run("features " + (frames / "000000_color.png").string() + " " +
          path("small_depth.png").string() + " --pixels 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "96x72 but depth is 10x10"));
  // A pixel outside.
  r = run("features " + (frames / "000000_color.png").string() + " " +
          (frames / "000000_depth.png").string() + " --pixels 500,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "outside"));
  // A corrupt model: no output folder appears.
  std::ofstream(path("bad.model")) << "not a model";
  r = run("segment " + path("bad.model").string() + " " + path("data").string() + " --out " +
          path("never").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "not a handseg model file"));
  EXPECT_FALSE(fs::exists(path("never")));
  // A missing input among several: nothing written.
  r = run("segment " + path("m.model").string() + " " + (frames / "000000_color.png").string() +
          " " + path("missing_depth.png").string() + " --out " + path("never2").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "missing_depth.png"));
  EXPECT_FALSE(fs::exists(path("never2")));
  // A tabular model where a frame model is needed, and the other way round.
  std::ofstream(path("t.csv")) << "a,b,label\n1,2,0\n3,4,1\n5,6,0\n7,8,1\n";
  ASSERT_EQ(run("forest train " + path("t.csv").string() + " --labels label --model " +
                path("t.model").string() + " --trees 2 --quiet")
                .status,
            0);
  r = run("segment " + path("t.model").string() + " " + path("data").string() + " --out " +
          path("never3").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "tabular"));
  r = run("forest predict " + path("m.model").string() + " " + path("t.csv").string() + " --out " +
          path("v.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(path("v.csv")));
  // A data set that is not one.
  fs::create_directories(path("not_a_dataset") / "empty");
  r = run("train " + path("not_a_dataset").string() + " --model " + path("x.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "no session"));
  EXPECT_FALSE(fs::exists(path("x.model")));
}

// .npy tables (float32 in C order, read in place; float64 in Fortran order, converted) give the
// votes of the same rows as CSV, and a non-finite value is named by row and column.
TEST_F(Cli, NpyTablesPredictLikeCsv) {
  const std::size_t rows = 300, cols = 3;
  auto value = [](std::size_t r, std::size_t c) {
    return c == 2 ? double((r * 37) % 11) : double((r >> c) % 2) + 0.25 * c;
  };
  std::ofstream csv(path("npy.csv"));
  csv << "c0,c1,c2,label\n";
  for (std::size_t r = 0; r < rows; ++r)
    csv << value(r, 0) << "," << value(r, 1) << "," << value(r, 2) << "," << (((r ^ (r >> 1)) & 1))
        << "\n";
  csv.close();
  write_npy(path("npy32.npy"), rows, cols, false, value);
  write_npy(path("npy64f.npy"), rows, cols, true, value);
  ASSERT_EQ(run("forest train " + path("npy.csv").string() + " --labels label --model " +
                path("npy.model").string() + " --trees 9 --quiet")
                .status,
            0);
  ASSERT_EQ(run("forest predict " + path("npy.model").string() + " " + path("npy.csv").string() +
                " --out " + path("npy_csv_votes.npy").string())
                .status,
            0);
  const std::vector<int> expected = read_votes_npy(path("npy_csv_votes.npy"));
  ASSERT_EQ(expected.size(), rows);
  EXPECT_NE(*std::min_element(expected.begin(), expected.end()),
            *std::max_element(expected.begin(), expected.end()));
  for (const char* table : {"npy32.npy", "npy64f.npy"}) {
    const Outcome r = run("forest predict " + path("npy.model").string() + " " +
                          path(table).string() + " --out " + path("npy_votes.npy").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(read_votes_npy(path("npy_votes.npy")), expected) << table;
  }
  // Trained from the .npy tables (binned from the mapped file), the forest is the CSV's.
  write_npy(path("npy_labels.npy"), rows, 1, false,
            [](std::size_t r, std::size_t) { return double((r ^ (r >> 1)) & 1); });
  for (const char* table : {"npy32.npy", "npy64f.npy"}) {
    const Outcome r = run("forest train " + path(table).string() + " --labels " +
                          path("npy_labels.npy").string() + " --model " +
                          path("npy_trained.model").string() + " --trees 9 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(run("forest predict " + path("npy_trained.model").string() + " " +
                  path("npy32.npy").string() + " --out " + path("npy_votes.npy").string())
                  .status,
              0);
    EXPECT_EQ(read_votes_npy(path("npy_votes.npy")), expected) << "trained on " << table;
  }
  write_npy(path("npy_nan.npy"), rows, cols, false,
            [&](std::size_t r, std::size_t c) { return r == 123 && c == 1 ? NAN : value(r, c); });
  const Outcome bad =
      run("forest predict " + path("npy.model").string() + " " + path("npy_nan.npy").string() +
          " --out " + path("npy_never.npy").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_TRUE(has(bad.output, "row 123, column 1")) << bad.output;
  EXPECT_FALSE(fs::exists(path("npy_never.npy")));
  // A table of over 2^20 values is checked on every core: the error still names the value, when
  // training (its quantile sample) and when predicting.
  auto wide = [](std::size_t r, std::size_t c) {
    return r == 4000 && c == 7 ? INFINITY : double((r + c) % 7);
  };
  write_npy(path("npy_large_nan.npy"), 4400, 240, false, wide);
  const Outcome large = run("forest train " + path("npy_large_nan.npy").string() + " --labels " +
                            path("npy_labels.npy").string() + " --model " +
                            path("npy_never.model").string() + " --quiet");
  EXPECT_EQ(large.status, 1);
  EXPECT_TRUE(has(large.output, "row 4000, column 7 is inf")) << large.output;
  EXPECT_FALSE(fs::exists(path("npy_never.model")));
  write_npy(path("npy_wide.npy"), rows, 240, false, wide);  // 300 clean rows of the same width
  ASSERT_EQ(run("forest train " + path("npy_wide.npy").string() + " --labels " +
                path("npy_labels.npy").string() + " --model " + path("npy_wide.model").string() +
                " --trees 2 --quiet")
                .status,
            0);
  const Outcome predicted =
      run("forest predict " + path("npy_wide.model").string() + " " +
          path("npy_large_nan.npy").string() + " --out " + path("npy_never.npy").string());
  EXPECT_EQ(predicted.status, 1);
  EXPECT_TRUE(has(predicted.output, "row 4000, column 7 is inf")) << predicted.output;
  EXPECT_FALSE(fs::exists(path("npy_never.npy")));
}

// Damaged and crafted tables: a clear error naming the file and the field, at once, without
// allocating what the header claims.
TEST_F(Cli, HostileTablesGiveClearErrors) {
  auto predict = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return run("forest predict " + path("hostile.model").string() + " " + path(name).string() +
               " --out " + path("never.npy").string());
  };
  std::ofstream(path("hostile.csv")) << "c0,c1,c2,label\n0,1,2,0\n1,2,3,1\n2,3,4,0\n3,4,5,1\n";
  ASSERT_EQ(run("forest train " + path("hostile.csv").string() + " --labels label --model " +
                path("hostile.model").string() + " --trees 3 --quiet")
                .status,
            0);
  auto npy = [](const std::string& dict, std::size_t data_bytes) {
    std::string header = dict;
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::string bytes("\x93NUMPY\x01\x00", 8);
    bytes += static_cast<char>(header.size() & 0xFF);
    bytes += static_cast<char>(header.size() >> 8);
    return bytes + header + std::string(data_bytes, '\0');
  };
  const struct {
    const char* name;
    std::string bytes;
    const char* expected;
  } cases[] = {
      {"huge_header.npy", std::string("\x93NUMPY\x02\x00\xff\xff\xff\xff", 12),
       "header length 4294967295 is larger than 64 KiB"},
      {"overflow.npy",
       npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296), }", 64),
       "truncated"},
      {"negative.npy", npy("{'descr': '<f4', 'fortran_order': False, 'shape': (-3, 3), }", 64),
       "'-3' is not a non-negative integer"},
      {"short.npy", npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1000000, 3), }", 64),
       "values of 4 bytes announced"},
      {"garbage_type.npy", npy("{'descr': '<fXYZ', 'fortran_order': False, 'shape': (2, 3), }", 24),
       ".npy type '<fXYZ' is not supported"},
      {"binary.csv", std::string("c0,c1,c2\n1,\x1b[2J\x07,3\n", 19),
       "'\\x1b[2J\\x07' is not a number"},
      {"blank.csv", "c0,c1,c2\n1, ,3\n", "' ' is not a number"},
  };
  for (const auto& c : cases) {
    const Outcome r = predict(c.name, c.bytes);
    EXPECT_EQ(r.status, 1) << c.name << ": " << r.output;
    EXPECT_TRUE(has(r.output, c.name)) << c.name << ": " << r.output;
    EXPECT_TRUE(has(r.output, c.expected))
        << c.name << ": expected '" << c.expected << "' in " << r.output;
    EXPECT_FALSE(has(r.output, "\x1b")) << "no control bytes reach the terminal";
  }
  EXPECT_FALSE(fs::exists(path("never.npy")));
}

// A small JPEG that declares 30000 x 30000 pixels is refused before it is decoded (the tool
// sets OpenCV's documented pixel limit), not decoded to 2.6 GB.
TEST_F(Cli, AnImageDeclaringHugeSizeIsRefusedBeforeDecoding) {
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC3, cv::Scalar(10, 20, 30)), jpeg));
  std::size_t sof = 0;
  while (sof + 9 < jpeg.size() && !(jpeg[sof] == 0xFF && jpeg[sof + 1] == 0xC0)) ++sof;
  ASSERT_LT(sof + 9, jpeg.size()) << "a baseline JPEG has a start-of-frame marker";
  for (std::size_t at : {sof + 5, sof + 7}) {  // height, then width, big-endian
    jpeg[at] = 30000 >> 8;
    jpeg[at + 1] = 30000 & 0xFF;
  }
  std::ofstream(path("bomb_color.jpg"), std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
  write_image_atomically(path("bomb_depth.png"), cv::Mat(16, 16, CV_16U, cv::Scalar(800)));
  const Outcome r = run("segment " + model() + " " + path("bomb_color.jpg").string() + " " +
                        path("bomb_depth.png").string() + " --focal 525 --out " +
                        path("bomb").string() + " --quiet");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "bomb_color.jpg: cannot decode the color image")) << r.output;
  EXPECT_FALSE(fs::exists(path("bomb") / "bomb_color_mask.png"));
}

TEST_F(Cli, PredictWritesTheLibrarysSoftVotes) {
  // Noisy labels and shallow trees: leaves mix both classes, so soft votes fall between 0 and 1.
  const std::size_t rows = 500;
  auto value = [](std::size_t r, std::size_t c) { return double((r * (7 + 6 * c)) % 23); };
  auto label = [&](std::size_t r) {
    return (value(r, 0) + value(r, 1) > 22) != (r % 5 == 0) ? 1 : 0;
  };
  std::ofstream csv(path("soft.csv"));
  csv << "c0,c1,label\n";
  for (std::size_t r = 0; r < rows; ++r)
    csv << value(r, 0) << "," << value(r, 1) << "," << label(r) << "\n";
  csv.close();
  write_npy(path("soft.npy"), rows, 2, false, value);
  ASSERT_EQ(run("forest train " + path("soft.csv").string() + " --labels label --model " +
                path("soft.model").string() + " --trees 7 --depth 3 --quiet")
                .status,
            0);
  const TabularModel model = load_tabular_model(path("soft.model"));
  FeatureMatrix x(rows, 2);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < 2; ++c) x.column(c)[r] = static_cast<float>(value(r, c));
  const std::vector<float> expected = model.forest.probabilities(x);
  EXPECT_TRUE(
      std::any_of(expected.begin(), expected.end(), [](float p) { return p > 0.f && p < 1.f; }));

  Outcome r =
      run("forest predict " + path("soft.model").string() + " " + path("soft.csv").string() +
          " --out " + path("soft_p.csv").string() + " --probabilities");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream written(path("soft_p.csv"));
  std::string line;
  std::getline(written, line);
  EXPECT_EQ(line, "probability");
  std::vector<float> from_csv;
  while (std::getline(written, line)) from_csv.push_back(std::stof(line));
  EXPECT_EQ(from_csv, expected) << "the CSV's digits read back as the same floats";

  r = run("forest predict " + path("soft.model").string() + " " + path("soft.npy").string() +
          " --out " + path("soft_p.npy").string() + " --probabilities");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(path("soft_p.npy"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 10u);
  const std::size_t header =
      10 + static_cast<unsigned char>(bytes[8]) + (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_TRUE(has(bytes.substr(0, header), "'descr': '<f4'"));
  ASSERT_EQ(bytes.size(), header + 4 * rows);
  std::vector<float> from_npy(rows);
  std::memcpy(from_npy.data(), bytes.data() + header, 4 * rows);
  EXPECT_EQ(from_npy, expected);
}

TEST_F(Cli, TabularForestRoundTrip) {
  std::ofstream csv(path("xor.csv"));
  csv << "x0,x1,noise,label\n";
  for (int i = 0; i < 400; ++i) {
    const int a = i % 2, b = (i / 2) % 2;
    csv << a << "," << b << "," << (i * 37) % 11 << "," << (a ^ b) << "\n";
  }
  csv.close();
  Outcome r = run("forest train " + path("xor.csv").string() + " --labels label --model " +
                  path("xor.model").string() + " --trees 10 --importance --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("forest predict " + path("xor.model").string() + " " + path("xor.csv").string() +
          " --out " + path("votes.csv").string());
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
  r = run("forest train " + path("nan.csv").string() + " --labels label --model " +
          path("n.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "finite"));
  std::ofstream(path("labels.csv")) << "a,label\n1,0\n2,3\n";
  r = run("forest train " + path("labels.csv").string() + " --labels label --model " +
          path("n.model").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "not 0 or 1"));
  EXPECT_FALSE(fs::exists(path("n.model")));
}

// Real recordings: the pipeline runs on real Kinect frames (skipped when the data is absent).
TEST_F(Cli, SegmentsRealRecordings) {
  const fs::path ntu = fs::path(HANDSEG_SHARED_DATA) / "ntu";
  if (!fs::exists(ntu / "P01_G01_01_color.jpg"))
    GTEST_SKIP() << "real recordings not found in " << ntu << ": skipped";
  const Outcome r =
      run("segment " + path("m.model").string() + " " + (ntu / "P01_G01_01_color.jpg").string() +
          " " + (ntu / "P01_G01_01_depth.png").string() + " --out " + path("real").string() +
          " --focal 529 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const cv::Mat mask =
      cv::imread((path("real") / "P01_G01_01_color_mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.size(), cv::Size(640, 480));
}

// Without a model, segment uses the installed default model, trained on real Kinect frames of
// people: on a real frame it marks the hand that nearest-object labeling finds.
TEST_F(Cli, TheDefaultModelFindsTheHandOnARealFrame) {
  const fs::path ntu = fs::path(HANDSEG_SHARED_DATA) / "ntu";
  if (!fs::exists(ntu / "P03_G05_06_color.jpg"))
    GTEST_SKIP() << "real recordings not found in " << ntu << ": skipped";
  const Outcome r = run("segment " + (ntu / "P03_G05_06_color.jpg").string() + " " +
                        (ntu / "P03_G05_06_depth.png").string() + " --out " +
                        path("default").string() + " --focal 529 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "segmented 1 frames")) << r.output;
  const cv::Mat mask =
      cv::imread((path("default") / "P03_G05_06_color_mask.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread((ntu / "P03_G05_06_depth.png").string(), cv::IMREAD_UNCHANGED);
  Intrinsics kinect;
  kinect.fx = 529;
  kinect.fy = 526;
  const cv::Mat truth = label_nearest(depth, kinect).mask;
  cv::Mat as_votes = mask > 0;
  as_votes.setTo(1, as_votes);
  EXPECT_GT(count_votes(as_votes, truth, 1).f1(0), 0.8);
  // Without a focal length the frame is refused: the model reads depth.
  const Outcome unknown = run("segment " + (ntu / "P03_G05_06_color.jpg").string() + " " +
                              (ntu / "P03_G05_06_depth.png").string() + " --out " +
                              path("default2").string() + " --quiet");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_TRUE(has(unknown.output, "focal length is unknown")) << unknown.output;
  EXPECT_TRUE(has(unknown.output, "give --focal F"))
      << "the tool names its own option: " << unknown.output;
}

// The installed real-time model by name: it finds the same hand, with 30 trees on 150 features
// and a no-depth forest on 60.
TEST_F(Cli, TheRealtimeModelByNameFindsTheHandOnARealFrame) {
  const Outcome inspected = run("inspect realtime");
  ASSERT_EQ(inspected.status, 0) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "realtime.model")) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "features: 150 of the 229")) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "on 60 color and texture features")) << inspected.output;
  EXPECT_TRUE(has(inspected.output, "forest: 30 trees")) << inspected.output;
  const Outcome typo = run("inspect realtim");
  EXPECT_EQ(typo.status, 2);
  EXPECT_TRUE(has(typo.output, "'realtim' is not a model file, nor an installed model"))
      << typo.output;
  const fs::path ntu = fs::path(HANDSEG_SHARED_DATA) / "ntu";
  if (!fs::exists(ntu / "P03_G05_06_color.jpg"))
    GTEST_SKIP() << "real recordings not found in " << ntu << ": skipped";
  const Outcome r = run("segment realtime " + (ntu / "P03_G05_06_color.jpg").string() + " " +
                        (ntu / "P03_G05_06_depth.png").string() + " --out " +
                        path("realtime").string() + " --focal 529 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const cv::Mat mask =
      cv::imread((path("realtime") / "P03_G05_06_color_mask.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread((ntu / "P03_G05_06_depth.png").string(), cv::IMREAD_UNCHANGED);
  Intrinsics kinect;
  kinect.fx = 529;
  kinect.fy = 526;
  cv::Mat as_votes = mask > 0;
  as_votes.setTo(1, as_votes);
  EXPECT_GT(count_votes(as_votes, label_nearest(depth, kinect).mask, 1).f1(0), 0.8);
}

// Other cameras: the focal length given is the camera file's, at the size given.
TEST_F(Cli, GeneratesScenesOfOtherCameras) {
  ASSERT_EQ(run("generate " + path("azure").string() +
                " --sessions 1 --frames 1 --size 160x90 --focal 75.6 --quiet")
                .status,
            0);
  const Session s = open_session(path("azure") / "session000");
  EXPECT_DOUBLE_EQ(s.intrinsics.fx, 75.6);
  EXPECT_EQ(s.read_frame(s.frames[0]).color.size(), cv::Size(160, 90));
  EXPECT_EQ(run("generate " + path("bad").string() + " --focal 0").status, 2);
}

// Recordings without a reference frame: label --nearest on generated scenes of a person facing
// the camera, whose exact masks it is measured against.
TEST_F(Cli, LabelsTheNearestObjectWithoutAReference) {
  ASSERT_EQ(run("generate " + path("people").string() +
                " --family person --sessions 1 --frames 4 --size 320x240 --seed 4 --quiet")
                .status,
            0);
  fs::remove(path("people/session000/reference_color.png"));
  fs::remove(path("people/session000/reference_depth.png"));
  const Outcome plain = run("label " + path("people").string() + " --quiet");
  EXPECT_EQ(plain.status, 1);
  EXPECT_TRUE(has(plain.output, "reference_color.png")) << plain.output;
  const Outcome r = run("label " + path("people").string() + " --nearest --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("people/session000/frames/000003_label.png")));
  EXPECT_TRUE(fs::exists(path("people/session000/review/000003_review.png")));
  const auto at = r.output.find("agreement with the existing masks: mean F1 ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GT(std::stod(r.output.substr(at + 43)), 60.0) << r.output;
  EXPECT_EQ(run("label " + path("people").string() + " --band 50").status, 2)
      << "--band needs --nearest";
}

}  // namespace
}  // namespace handseg
