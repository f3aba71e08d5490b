#include "handseg/labeling/nearest_labeling.hpp"

#include <gtest/gtest.h>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

// A person facing the camera: a wall at 2 m, a torso at 1 m, a hand at 0.7 m on an arm that runs
// down and back from it, a speckle nearer than everything, and a hole.
TEST(NearestLabeling, TheNearestBlobCutAtAMetricRadius) {
  cv::Mat depth(240, 320, CV_16U, cv::Scalar(2000));
  depth(cv::Rect(160, 60, 140, 180)).setTo(1000);  // torso
  depth(cv::Rect(100, 100, 40, 40)).setTo(700);    // hand
  for (int y = 140; y < 240; ++y) depth(cv::Rect(110, y, 20, 1)).setTo(740 + (y - 140) / 2);  // arm
  depth.at<std::uint16_t>(20, 20) = 300;      // speckle
  depth(cv::Rect(40, 200, 10, 10)).setTo(0);  // hole
  const LabelingResult r = label_nearest(depth, Intrinsics::with_focal_length(262.5));
  EXPECT_EQ(r.mask.at<std::uint8_t>(120, 120), mask_value::skin) << "the hand";
  EXPECT_EQ(r.mask.at<std::uint8_t>(101, 101), mask_value::skin);
  EXPECT_EQ(r.mask.at<std::uint8_t>(150, 120), mask_value::skin)
      << "the wrist lies within the radius";
  EXPECT_EQ(r.mask.at<std::uint8_t>(230, 120), mask_value::non_skin) << "the forearm beyond 0.11 m";
  EXPECT_EQ(r.mask.at<std::uint8_t>(150, 200), mask_value::non_skin)
      << "the torso is beyond the band";
  EXPECT_EQ(r.mask.at<std::uint8_t>(20, 20), mask_value::non_skin)
      << "a speckle is not the nearest object";
  EXPECT_EQ(r.mask.at<std::uint8_t>(205, 45), mask_value::invalid);
  EXPECT_EQ(r.kept, 1);
  EXPECT_GT(r.hand_area_px, 1600.0);
  EXPECT_LT(r.hand_area_px, 1600.0 + 20 * 60);
  // A larger radius takes in the forearm.
  NearestLabelingParameters wide;
  wide.radius_m = 0.5;
  EXPECT_EQ(label_nearest(depth, Intrinsics::with_focal_length(262.5), wide)
                .mask.at<std::uint8_t>(230, 120),
            mask_value::skin);
  // The focal length is needed; an empty depth gives no hand.
  EXPECT_THROW(label_nearest(depth, Intrinsics{}), Error);
  const LabelingResult none =
      label_nearest(cv::Mat(10, 10, CV_16U, cv::Scalar(0)), Intrinsics::with_focal_length(525));
  EXPECT_EQ(none.kept, 0);
  EXPECT_EQ(cv::countNonZero(none.mask), 0);
}

}  // namespace handseg
