// A model trained with color smoothing: its forest is the one trained on the frames as
// recorded, and every segmentation of the model (whole frame or RoI) smooths the frame first.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "support/error_of.hpp"
#include "support/small_trained_model.hpp"

namespace handseg {
namespace {

class ColorSmoothingModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ModelTrainingOptions o = testing::small_model_options();
    o.skin_threshold = 4;  // the same for both: only the forests are compared
    plain_ = new testing::SmallTrainedModel("color-smoothing-plain", 900, o);
    o.color_smoothing_px = 2.0;
    smoothing_ = new testing::SmallTrainedModel("color-smoothing", 900, o);
  }
  static void TearDownTestSuite() {
    delete plain_;
    delete smoothing_;
  }
  inline static testing::SmallTrainedModel* plain_ = nullptr;
  inline static testing::SmallTrainedModel* smoothing_ = nullptr;
};

TEST_F(ColorSmoothingModel, TheForestIsTrainedOnTheFramesAsRecorded) {
  EXPECT_EQ(smoothing_->model.features.color_smoothing_px, 2.0);
  EXPECT_EQ(model_file_version(smoothing_->model), 8u);
  Model unsmoothed = smoothing_->model;
  unsmoothed.features.color_smoothing_px = 0.0;
  EXPECT_EQ(serialize_model(unsmoothed), serialize_model(plain_->model));
}

// Its votes on a frame are the same forest's votes, without the smoothing, on the smoothed frame.
TEST_F(ColorSmoothingModel, TheSegmenterSmoothsEveryFrameItSegments) {
  const Segmenter smoothing(smoothing_->model, 2);
  const Segmenter plain(plain_->model, 2);
  const Frame& frame = smoothing_->frame;
  Frame smoothed = frame;
  smoothed.color = cv::Mat();  // its own pixels, not the frame's
  cv::GaussianBlur(frame.color, smoothed.color, cv::Size(), 2.0);
  const SegmentRequest votes(SegmentOutput::votes);
  const cv::Mat v = smoothing.segment(frame, votes);
  EXPECT_EQ(cv::norm(v, plain.segment(smoothed, votes), cv::NORM_INF), 0.0);
  const cv::Rect roi(20, 10, 60, 50);  // a RoI's votes too: the whole frame is smoothed
  EXPECT_EQ(cv::norm(smoothing.segment(frame, {SegmentOutput::votes, roi})(roi),
                     plain.segment(smoothed, {SegmentOutput::votes, roi})(roi), cv::NORM_INF),
            0.0);
  EXPECT_GT(cv::countNonZero(v != plain.segment(frame, votes)), 0)
      << "a test that can fail: the smoothing changes the votes";
}

TEST_F(ColorSmoothingModel, ASigmaOutside0To16IsRefused) {
  Model bad = smoothing_->model;
  bad.features.color_smoothing_px = 20.0;
  const std::string message = testing::error_of([&] { Segmenter s(bad); });
  EXPECT_NE(message.find("color smoothing of sigma 20 px is not within 0..16"), std::string::npos)
      << message;
  ModelTrainingOptions o = testing::small_model_options();
  o.color_smoothing_px = -1.0;
  EXPECT_NE(testing::error_of([&] { train_model({}, o); }).find("not within 0..16"),
            std::string::npos);
}

}  // namespace
}  // namespace handseg
