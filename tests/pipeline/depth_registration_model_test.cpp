// A model with a depth registration: it says so in its file (format version 9) and its
// description; a frame whose depth lies further off its color is segmented with its depth moved
// back (whole frame, RoI, prepare and prepared_votes alike), unless the request keeps it as it
// comes; a bad range is refused. Training keeps the registration of 10 or more frames and none
// of fewer.

#include <gtest/gtest.h>

#include "handseg/io/dataset.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "support/error_of.hpp"
#include "support/generated_sessions.hpp"
#include "support/small_trained_model.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

class DepthRegistrationModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    trained_ =
        new testing::SmallTrainedModel("depth-registration", 900, testing::small_model_options());
    registered_ = new Model(trained_->model);
    registered_->features.depth_registration = DepthRegistration{0, 0, 0, 0};
  }
  static void TearDownTestSuite() {
    delete registered_;
    delete trained_;
  }
  inline static testing::SmallTrainedModel* trained_ = nullptr;
  inline static Model* registered_ = nullptr;
};

// A textured wall with a skin-colored box in front, the box's depth moved by `offset` against
// its color, at the reference focal length (the small model's votes on it are what they are;
// only their equality is tested).
Frame box_frame(cv::Point offset) {
  Frame f;
  f.color = cv::Mat(96, 128, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(f.color, cv::RNG::UNIFORM, cv::Scalar::all(80), cv::Scalar::all(120));
  const cv::Rect box(30, 20, 60, 50);
  f.color(box).setTo(cv::Scalar(120, 150, 210));
  f.depth = cv::Mat(96, 128, CV_16UC1, cv::Scalar(2000));
  f.depth(box + offset).setTo(700);
  f.intrinsics = Intrinsics::with_focal_length(kReferenceFocalPx);
  return f;
}

TEST_F(DepthRegistrationModel, SavesAsVersion9AndLoadsTheSame) {
  Model m = *registered_;
  m.features.depth_registration = DepthRegistration{-2, 3, -2, 1};
  EXPECT_EQ(model_file_version(m), 9u);
  const std::string bytes = serialize_model(m);
  const Model loaded = deserialize_model(bytes, "m");
  ASSERT_TRUE(loaded.features.depth_registration);
  EXPECT_EQ(loaded.features.depth_registration->min_dx, -2);
  EXPECT_EQ(loaded.features.depth_registration->max_dx, 3);
  EXPECT_EQ(loaded.features.depth_registration->min_dy, -2);
  EXPECT_EQ(loaded.features.depth_registration->max_dy, 1);
  EXPECT_EQ(serialize_model(loaded), bytes);
  EXPECT_NE(describe_model(loaded).find("depth registration: the training frames' depth lay -2..3 "
                                        "px right and -2..1 px below"),
            std::string::npos)
      << describe_model(loaded);
  EXPECT_LT(model_file_version(trained_->model), 9u) << "models without it keep the older bytes";
}

TEST_F(DepthRegistrationModel, DepthFurtherOffIsMovedBackBeforeTheFrameIsSegmented) {
  const Segmenter registering(*registered_, 2), plain(trained_->model, 2);
  const Frame off = box_frame({4, 0});
  Frame on = off;  // its depth moved back, nothing where it came from beyond the border
  on.depth = shifted_depth(off.depth, {-4, 0});
  const SegmentRequest votes(SegmentOutput::votes);
  const cv::Mat v = registering.segment(off, votes);
  EXPECT_EQ(cv::norm(v, plain.segment(on, votes), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(v != plain.segment(off, votes)), 0)
      << "a test that can fail: the moved depth changes the votes";
  SegmentRequest as_it_comes(SegmentOutput::votes);
  as_it_comes.correct_registration = false;
  EXPECT_EQ(
      cv::norm(registering.segment(off, as_it_comes), plain.segment(off, votes), cv::NORM_INF),
      0.0);
  const cv::Rect roi(20, 10, 80, 70);
  EXPECT_EQ(cv::norm(registering.segment(off, {SegmentOutput::votes, roi}),
                     plain.segment(on, {SegmentOutput::votes, roi}), cv::NORM_INF),
            0.0);
  Segmenter::Workspace w;
  registering.prepare(off, w);
  EXPECT_EQ(cv::norm(registering.prepared_votes(off, w), plain.segment(on, votes), cv::NORM_INF),
            0.0);
  EXPECT_EQ(registering.registration_shift(off), cv::Point(-4, 0));
  EXPECT_EQ(plain.registration_shift(off), cv::Point(0, 0));
  // Depth within the range is left as it comes.
  const Frame within = box_frame({0, 0});
  EXPECT_EQ(registering.registration_shift(within), cv::Point(0, 0));
  EXPECT_EQ(
      cv::norm(registering.segment(within, votes), plain.segment(within, votes), cv::NORM_INF),
      0.0);
}

TEST_F(DepthRegistrationModel, ABadRangeIsRefused) {
  Model bad = *registered_;
  bad.features.depth_registration = DepthRegistration{2, 1, 0, 0};
  const testing::TemporaryFolder out("depth-registration-bad");
  const std::string message = testing::error_of([&] { save_model(bad, out.path() / "m.model"); });
  EXPECT_NE(message.find("depth registration's offsets 2..1"), std::string::npos) << message;
  EXPECT_NE(testing::error_of([&] { Segmenter s(bad); }).find("depth registration"),
            std::string::npos);
}

TEST(DepthRegistrationTraining, TenFramesWithDepthEdgesGiveARegistrationFewerNone) {
  const testing::TemporaryFolder folder("depth-registration-training");
  testing::write_generated_sessions(folder.path(), 3, 4, 40, 320, 240);
  const std::vector<Session> sessions = open_dataset(folder.path());
  ModelTrainingOptions o = testing::small_model_options();
  o.choose_threshold = false;
  ModelTrainingReport report;
  const Model model = train_model(sessions, o, {}, {}, &report);
  EXPECT_GE(report.registered_images, 10u);
  ASSERT_TRUE(model.features.depth_registration);
  EXPECT_TRUE(is_valid_depth_registration(*model.features.depth_registration));
  o.depth_registration = false;
  EXPECT_FALSE(train_model(sessions, o).features.depth_registration);
  o.depth_registration = true;
  const std::vector<Session> two(sessions.begin(), sessions.begin() + 2);  // 8 frames
  EXPECT_FALSE(train_model(two, o).features.depth_registration);
}

}  // namespace
}  // namespace handseg
