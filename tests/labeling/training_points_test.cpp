#include "handseg/labeling/training_points.hpp"

#include <gtest/gtest.h>

#include <set>

namespace handseg {

TEST(TrainingPoints, DrawsTheAskedNumbersAmongValidLabelledPixels) {
  cv::Mat mask(100, 100, CV_8U, cv::Scalar(255)), depth(100, 100, CV_16U, cv::Scalar(800));
  mask(cv::Rect(0, 0, 50, 100)).setTo(128);  // 5000 skin
  mask(cv::Rect(0, 0, 10, 10)).setTo(0);     // invalid ground truth
  depth(cv::Rect(90, 0, 10, 100)).setTo(0);  // invalid depth: never a point
  TrainingPointParameters p;
  const TrainingPoints t = draw_training_points(mask, depth, p, 1);
  ASSERT_EQ(t.pixels.size(), 2000u);
  EXPECT_EQ(t.skin_available, 5000u - 100u);
  EXPECT_EQ(t.non_skin_available, 5000u - 1000u);
  std::set<std::pair<int, int>> distinct;
  for (std::size_t i = 0; i < t.pixels.size(); ++i) {
    const auto& px = t.pixels[i];
    distinct.insert({px.x, px.y});
    EXPECT_EQ(mask.at<std::uint8_t>(px) == 128, t.labels[i] == 1);
    EXPECT_NE(mask.at<std::uint8_t>(px), 0);
    EXPECT_GT(depth.at<std::uint16_t>(px), 10);
  }
  EXPECT_EQ(distinct.size(), 2000u);  // without replacement
  // Reproducible from the seed, different for another.
  EXPECT_EQ(draw_training_points(mask, depth, p, 1).pixels, t.pixels);
  EXPECT_NE(draw_training_points(mask, depth, p, 2).pixels, t.pixels);
  // Spread over the whole image: both halves of the skin area are hit.
  int upper = 0;
  for (std::size_t i = 0; i < 1000; ++i) upper += t.pixels[i].y < 50;
  EXPECT_NEAR(upper, 500, 80);
  // Without a depth image (color-only models), invalid-depth pixels are drawn too.
  const TrainingPoints color_only = draw_training_points(mask, cv::Mat(), p, 1);
  EXPECT_EQ(color_only.non_skin_available, 5000u);
  EXPECT_EQ(color_only.skin_available, 5000u - 100u);
}

TEST(TrainingPoints, FewerAvailableTakesAllAndRoiRestricts) {
  cv::Mat mask(40, 40, CV_8U, cv::Scalar(255)), depth(40, 40, CV_16U, cv::Scalar(800));
  mask(cv::Rect(5, 5, 3, 3)).setTo(128);
  const TrainingPoints t = draw_training_points(mask, depth, {}, 3);
  EXPECT_EQ(t.skin_available, 9u);
  EXPECT_EQ(std::count(t.labels.begin(), t.labels.end(), 1), 9);
  EXPECT_EQ(std::count(t.labels.begin(), t.labels.end(), 0), 1000);
  const TrainingPoints in_roi = draw_training_points(mask, depth, {}, 3, cv::Rect(0, 0, 10, 10));
  EXPECT_EQ(in_roi.pixels.size(), 100u);
  for (const auto& p : in_roi.pixels) EXPECT_TRUE(p.x < 10 && p.y < 10);
}

}  // namespace handseg
