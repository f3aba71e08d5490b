// A model trained with color constancy: it says so in its file (format version 7) and in its
// description, balances every frame it segments (whole frame or RoI), and a norm outside 1..16
// is refused when the model is saved or segments.

#include <gtest/gtest.h>

#include "handseg/io/dataset.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "support/error_of.hpp"
#include "support/small_trained_model.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

class ColorConstancyModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ModelTrainingOptions o = testing::small_model_options();
    o.features = FeatureChoice::color();  // the color features alone, which a light changes
    o.color_constancy = ShadesOfGray{4.0};
    trained_ = new testing::SmallTrainedModel("color-constancy", 700, o);
    model_ = &trained_->model;
    frame_ = &trained_->frame;
  }
  static void TearDownTestSuite() { delete trained_; }
  inline static testing::SmallTrainedModel* trained_ = nullptr;
  inline static const Model* model_ = nullptr;
  inline static const Frame* frame_ = nullptr;
};

TEST_F(ColorConstancyModel, SavesAsVersion7AndLoadsTheSame) {
  ASSERT_TRUE(model_->features.color_constancy);
  EXPECT_EQ(model_->features.color_constancy->p, 4.0);
  EXPECT_EQ(model_file_version(*model_), 7u);
  const std::string bytes = serialize_model(*model_);
  const Model loaded = deserialize_model(bytes, "m");
  ASSERT_TRUE(loaded.features.color_constancy);
  EXPECT_EQ(loaded.features.color_constancy->p, 4.0);
  EXPECT_EQ(serialize_model(loaded), bytes);
  EXPECT_NE(describe_model(loaded).find("colors balanced per frame: shades of gray, p 4.0"),
            std::string::npos)
      << describe_model(loaded);
  Model without = *model_;
  without.features.color_constancy.reset();
  EXPECT_LT(model_file_version(without), 7u) << "models without it keep the older bytes";
}

// Every segmentation of the model balances the frame first: its votes on a warm or cool copy
// of a frame are the same forest's votes, without the balance, on the balanced copy.
TEST_F(ColorConstancyModel, TheSegmenterBalancesEveryFrameItSegments) {
  const Segmenter balancing(*model_, 2);
  Model plain_model = *model_;
  plain_model.features.color_constancy.reset();
  const Segmenter plain(plain_model, 2);
  const SegmentRequest votes(SegmentOutput::votes);
  int differ_unbalanced = 0;
  for (const cv::Scalar& light : {cv::Scalar(0.8, 1.0, 1.15), cv::Scalar(1.15, 1.0, 0.8)}) {
    Frame tinted = *frame_;
    tinted.color = cv::Mat();  // its own pixels, not the frame's
    cv::multiply(frame_->color, light, tinted.color);
    Frame balanced = tinted;
    balanced.color = balance_colors(tinted.color, *model_->features.color_constancy);
    const cv::Mat v = balancing.segment(tinted, votes);
    EXPECT_EQ(cv::norm(v, plain.segment(balanced, votes), cv::NORM_INF), 0.0) << light;
    const cv::Rect roi(20, 10, 60, 50);  // a RoI's votes too: the balance is the whole frame's
    EXPECT_EQ(cv::norm(balancing.segment(tinted, {SegmentOutput::votes, roi})(roi),
                       plain.segment(balanced, {SegmentOutput::votes, roi})(roi), cv::NORM_INF),
              0.0)
        << light;
    differ_unbalanced += cv::countNonZero(v != plain.segment(tinted, votes));
  }
  EXPECT_GT(differ_unbalanced, 0) << "a test that can fail: the balance changes the votes";
}

TEST_F(ColorConstancyModel, ANormOutside1To16IsRefused) {
  Model bad = *model_;
  bad.features.color_constancy = ShadesOfGray{0.5};
  const testing::TemporaryFolder out("color-constancy-bad");
  const std::string message = testing::error_of([&] { save_model(bad, out.path() / "m.model"); });
  EXPECT_NE(message.find("norm p is 0.5"), std::string::npos) << message;
  EXPECT_NE(testing::error_of([&] { Segmenter s(bad); }).find("norm p"), std::string::npos);
}

}  // namespace
}  // namespace handseg
