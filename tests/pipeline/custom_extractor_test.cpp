// Extractors written outside the library (features/extractor.hpp): they compose with the 229,
// prepare their planes, train, save, load through a catalog and segment; the wrong ones fail
// with a message that names them. The extractors are the example's
// (examples/future_work_extractors.hpp).

#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "future_work_extractors.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"
#include "support/error_of.hpp"
#include "support/generated_sessions.hpp"
#include "support/run_cli.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

std::vector<std::shared_ptr<const Extractor>> future_work_extractors(int half_size = 2) {
  return {make_extractor(future_work::GaborEnergy()),
          make_extractor(future_work::ColorStatistics(half_size))};
}

using testing::error_of;

Frame small_frame(std::uint64_t seed = 5) {
  SceneParameters p;
  p.cols = 96;
  p.rows = 72;
  return generate_session(p, 1, seed).frames[0].frame;
}

TEST(CustomExtractors, FollowTheBuiltInFeaturesWithTheirNamesPlanesAndInputs) {
  const HandFeatures set = make_hand_features({}, DepthDifference(), future_work_extractors());
  ASSERT_EQ(set.size(), 229u + 12u);
  EXPECT_EQ(set.name(228), "depth.99");
  EXPECT_EQ(set.name(229), "gabor_energy.s1.re");
  EXPECT_EQ(set.name(235), "color_statistics.5x5.mean.r");
  EXPECT_EQ(set.name(240), "color_statistics.5x5.std.b");
  EXPECT_EQ(set.group_name(229), "gabor_energy");
  EXPECT_EQ(set.group_name(240), "color_statistics");
  EXPECT_EQ(set.index_of("color_statistics.5x5.std.g"), 239);
  EXPECT_FALSE(set.uses_depth(240));
  // Their planes follow the built-in ones; a plane sample at the pixel.
  EXPECT_EQ(set.descriptor(229).plane, plane::count);
  EXPECT_EQ(set.descriptor(240).plane, plane::count + 11);
  // The Gabor energy reads the 48 Gabor planes; the color statistics read the frame only.
  const PlaneMask energy = set.planes_needed({229});
  EXPECT_TRUE(energy[plane::gabor] && energy[plane::gabor + 47] && energy[plane::count]);
  EXPECT_FALSE(energy[plane::rgb] || energy[plane::count + 6]);
  const PlaneMask statistics = set.planes_needed({235});
  EXPECT_EQ(statistics.count(), 1u);
  EXPECT_EQ(FeatureChoice::all().resolve(set).size(), 241u);
}

TEST(CustomExtractors, PrepareWhatTheyPromiseOverTheFrameAndOverAnArea) {
  const HandFeatures set = make_hand_features({}, DepthDifference(), future_work_extractors());
  const Frame frame = small_frame();
  PreparedFrame whole;
  set.prepare(frame, set.planes_needed(set.all()), whole, 2);
  // Gabor energy: the sum of |Re| over the 8 orientations of scale 2, computed here apart.
  const int x = 40, y = 30;
  float sum = 0.f;
  for (int o = 0; o < 8; ++o)
    sum += std::abs(whole.planes[plane::gabor + 2 * (8 + o)].at<float>(y, x));
  EXPECT_EQ(whole.planes[plane::count + 2].at<float>(y, x), sum);
  // Color statistics: mean and deviation of G over the 5x5 patch, edge replicated at (0, 0).
  for (const cv::Point p : {cv::Point(x, y), cv::Point(0, 0)}) {
    double s = 0, s2 = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const cv::Point q(std::clamp(p.x + dx, 0, frame.cols() - 1),
                          std::clamp(p.y + dy, 0, frame.rows() - 1));
        const double g = frame.color.at<cv::Vec3b>(q)[1];
        s += g;
        s2 += g * g;
      }
    const double mean = s / 25, deviation = std::sqrt(std::max(0.0, s2 / 25 - mean * mean));
    EXPECT_FLOAT_EQ(whole.planes[plane::count + 6 + 1].at<float>(p), static_cast<float>(mean / 255))
        << p;
    EXPECT_NEAR(whole.planes[plane::count + 9 + 1].at<float>(p), deviation / 255, 1e-6) << p;
  }
  // Over an area, the statistics read the frame around it (reach 2): the same values.
  const cv::Rect area(30, 20, 20, 16);
  PreparedFrame part;
  set.prepare(frame, set.planes_needed({235, 236, 237, 238, 239, 240}), part, 1, "frame", area);
  EXPECT_EQ(part.area, cv::Rect(28, 18, 24, 20));
  for (int k = 6; k < 12; ++k)
    EXPECT_EQ(cv::countNonZero(part.planes[plane::count + k](area) !=
                               whole.planes[plane::count + k](area)),
              0)
        << k;
}

class CustomModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new testing::TemporaryFolder("custom-extractors");
    testing::write_generated_sessions(folder_->path(), 2, 3, 300, 128, 96);
    ModelTrainingOptions o;
    o.forest.trees = 10;
    o.forest.max_depth = 12;
    o.points.skin = o.points.non_skin = 200;
    o.extractors = future_work_extractors();
    model_ = new Model(train_model(open_dataset(folder_->path()), o));
    o.features = FeatureChoice::range(229, 240);  // the 12 new features alone
    own_only_ = new Model(train_model(open_dataset(folder_->path()), o));
  }
  static void TearDownTestSuite() {
    delete own_only_;
    delete model_;
    delete folder_;
  }
  static testing::TemporaryFolder* folder_;
  static Model* model_;
  static Model* own_only_;
};
testing::TemporaryFolder* CustomModel::folder_ = nullptr;
Model* CustomModel::model_ = nullptr;
Model* CustomModel::own_only_ = nullptr;

TEST_F(CustomModel, TrainsOnTheNewFeaturesBesideTheBuiltInOnes) {
  ASSERT_EQ(model_->selected.size(), 241u);
  ASSERT_EQ(model_->importance.scaled.size(), 241u);
  double own = 0;
  for (std::size_t j = 229; j < 241; ++j) own += model_->importance.scaled[j];
  EXPECT_GT(own, 0.0) << "some tree splits on a new feature";
  ASSERT_EQ(own_only_->selected.size(), 12u);
  EXPECT_GT(own_only_->training.oob_accuracy, 0.7);
}

TEST_F(CustomModel, SavesLoadsThroughACatalogAndSegmentsAsBefore) {
  const std::string bytes = serialize_model(*model_);
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  EXPECT_EQ(version, 4u);
  const Model loaded = deserialize_model(bytes, "custom.model", future_work::catalog());
  EXPECT_EQ(serialize_model(loaded), bytes);
  const Frame frame = small_frame(77);
  const cv::Mat before = Segmenter(*model_).segment(frame, {SegmentOutput::votes});
  const cv::Mat after = Segmenter(loaded).segment(frame, {SegmentOutput::votes});
  EXPECT_EQ(cv::countNonZero(before != after), 0);
  EXPECT_GT(cv::countNonZero(before), 0) << "a test that can fail: some pixel has votes";
  EXPECT_NE(describe_model(loaded).find("extractor color_statistics version 1: 6 features"),
            std::string::npos);
  EXPECT_NE(describe_model(loaded).find("handseg model, format version 4\n"), std::string::npos);
  // A model without extractors of its own stays version 3.
  Model plain = *own_only_;
  plain.features.extractors.clear();
  plain.selected = {0};
  plain.importance = {};
  std::memcpy(&version, serialize_model(plain).data() + 8, 4);
  EXPECT_EQ(version, 3u);
  EXPECT_NE(describe_model(plain).find("handseg model, format version 3\n"), std::string::npos);
}

TEST_F(CustomModel, ARoiVotesAsTheWholeFrameOnTheNewFeatures) {
  // The model of the new features alone: exact arithmetic from the frame (no transform), so a
  // RoI's votes equal the whole frame's there, reach included.
  const Segmenter segmenter(*own_only_);
  const Frame frame = small_frame(78);
  Segmenter::Workspace w;
  const cv::Mat whole = segmenter.segment(frame, w, {SegmentOutput::votes});
  for (const cv::Rect roi :
       {cv::Rect(20, 15, 40, 30), cv::Rect(0, 0, 17, 13), cv::Rect(80, 60, 16, 12)}) {
    const cv::Mat part = segmenter.segment(frame, w, {SegmentOutput::votes, roi});
    EXPECT_EQ(cv::countNonZero(part(roi) != whole(roi)), 0) << roi;
  }
}

TEST_F(CustomModel, ALoaderWithoutTheExtractorsFailsNamingThem) {
  const std::string bytes = serialize_model(*model_);
  EXPECT_NE(error_of([&] { deserialize_model(bytes, "custom.model"); })
                .find("custom.model: the model's features include the extractor 'gabor_energy' "
                      "(version 1), which this "
                      "program does not provide (its extractor catalog has none"),
            std::string::npos);
  ExtractorCatalog half;
  half.add("gabor_energy", [](std::uint32_t, const std::string&) {
    return make_extractor(future_work::GaborEnergy());
  });
  EXPECT_NE(error_of([&] { deserialize_model(bytes, "m", half); })
                .find("'color_statistics' (version 1), which this program does not provide (its "
                      "extractor catalog has gabor_energy"),
            std::string::npos);
  // Kept unmade, the model describes itself but does not segment.
  const Model described = deserialize_model(bytes, "m", ExtractorCatalog(half).keep_unknown());
  EXPECT_NE(describe_model(described).find(
                "color_statistics version 1: 6 features (not provided by this program)"),
            std::string::npos);
  EXPECT_EQ(described.features.name(235), "color_statistics.0");
  EXPECT_NE(
      error_of([&] {
        Segmenter{described};
      }).find("extractor 'color_statistics' (version 1), which this program does not provide"),
      std::string::npos);
  // A factory that refuses the saved version or parameters, or makes something else.
  ExtractorCatalog refusing = future_work::catalog();
  refusing.add("color_statistics",
               [](std::uint32_t, const std::string&) -> std::shared_ptr<const Extractor> {
                 throw Error("color_statistics version 1 is not known (this program has 2)");
               });
  EXPECT_NE(error_of([&] { deserialize_model(bytes, "m", refusing); })
                .find("m: the extractor 'color_statistics' (version 1) cannot be made: "
                      "color_statistics version 1 is not known"),
            std::string::npos);
  ExtractorCatalog other = future_work::catalog();
  other.add("color_statistics", [](std::uint32_t, const std::string&) {
    return make_extractor(future_work::ColorStatistics(3));
  });
  EXPECT_NE(error_of([&] { deserialize_model(bytes, "m", other); }).find("other parameters"),
            std::string::npos);
}

TEST_F(CustomModel, TheToolDescribesTheModelButCannotSegmentWithIt) {
  const std::string file = (folder_->path() / "custom.model").string();
  save_model(*model_, file);
  const testing::Outcome inspected = testing::run("inspect " + file);
  EXPECT_EQ(inspected.status, 0) << inspected.output;
  EXPECT_NE(inspected.output.find("features: 241 of the 241-feature RGB-D layout"),
            std::string::npos)
      << inspected.output;
  EXPECT_NE(inspected.output.find(
                "extractor gabor_energy version 1: 6 features (not provided by this program)"),
            std::string::npos)
      << inspected.output;
  const std::string frames = (folder_->path() / "s0" / "frames").string();
  const testing::Outcome segmented = testing::run("segment " + file + " " + frames + " --out " +
                                                  (folder_->path() / "out").string() + " --quiet");
  EXPECT_NE(segmented.status, 0);
  EXPECT_NE(segmented.output.find(
                "the extractor 'gabor_energy' (version 1), which this program does not provide"),
            std::string::npos)
      << segmented.output;
}

// An extractor of wrong declarations, each check at a time.
class Misdeclared : public Extractor {
 public:
  std::string name_ = "misdeclared";
  int dx_ = 0;
  std::size_t plane_ = 0;
  std::size_t planes_ = 1;
  std::string name() const override { return name_; }
  std::uint32_t version() const override { return 1; }
  std::size_t plane_count() const override { return planes_; }
  std::size_t size() const override { return 1; }
  ExtractorFeature feature(std::size_t) const override { return {plane_, dx_, 0}; }
  void prepare(const ExtractorPlanes& planes) const override { planes.output(0).setTo(1.f); }
};

TEST(CustomExtractors, WrongDeclarationsFailNamingTheExtractor) {
  auto error_with = [](const std::function<void(Misdeclared&)>& change) {
    auto e = std::make_shared<Misdeclared>();
    change(*e);
    return error_of([&] { make_hand_features({}, DepthDifference(), {e}); });
  };
  EXPECT_NE(error_with([](Misdeclared& e) {
              e.name_ = "bad name";
            }).find("extractor 'bad name': a name is 1 to 64 letters"),
            std::string::npos);
  EXPECT_NE(error_with([](Misdeclared& e) {
              e.dx_ = 2;
            }).find("extractor 'misdeclared': feature 0 reads 2 pixels away"),
            std::string::npos);
  EXPECT_NE(
      error_with([](Misdeclared& e) { e.plane_ = 1; }).find("feature 0 reads plane 1 of its 1"),
      std::string::npos);
  EXPECT_NE(error_with([](Misdeclared& e) {
              e.planes_ = plane::capacity;
            }).find("the extractors' planes exceed"),
            std::string::npos);
  EXPECT_EQ(error_with([](Misdeclared&) {}), "");
  const auto twice = std::make_shared<Misdeclared>();
  EXPECT_NE(error_of([&] {
              make_hand_features({}, DepthDifference(), {twice, twice});
            }).find("'misdeclared' is given twice"),
            std::string::npos);
  // An extractor that reads a built-in plane it did not ask for, or replaces its plane.
  class Greedy : public Misdeclared {
    void prepare(const ExtractorPlanes& planes) const override {
      planes.output(0) = planes.input(plane::lab).clone();
    }
  };
  const HandFeatures set = make_hand_features({}, DepthDifference(), {std::make_shared<Greedy>()});
  PreparedFrame prepared;
  EXPECT_NE(error_of([&] { set.prepare(small_frame(), set.planes_needed({229}), prepared); })
                .find("extractor 'misdeclared': extractor: built-in plane 6 was read but not "
                      "prepared; list it in the extractor's inputs()"),
            std::string::npos);
  class Replacing : public Misdeclared {
    void prepare(const ExtractorPlanes& planes) const override {
      planes.output(0) = cv::Mat(planes.frame().color.size(), CV_32F, cv::Scalar(0));
    }
  };
  const HandFeatures replacing =
      make_hand_features({}, DepthDifference(), {std::make_shared<Replacing>()});
  EXPECT_NE(error_of([&] {
              replacing.prepare(small_frame(), replacing.planes_needed({229}), prepared);
            }).find("extractor 'misdeclared': plane 0 was replaced"),
            std::string::npos);
}

}  // namespace
}  // namespace handseg
