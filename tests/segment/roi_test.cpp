#include "handseg/segment/roi.hpp"

#include <gtest/gtest.h>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

// A vertical bar of skin from the bottom edge up to row 50, at 1 m: r = 0.1 * 525 / 1 = 52.5 px.
void bar(cv::Mat& mask, cv::Mat& depth) {
  mask = cv::Mat(240, 320, CV_8U, cv::Scalar(255));
  depth = cv::Mat(240, 320, CV_16U, cv::Scalar(1000));
  mask(cv::Rect(100, 50, 10, 190)).setTo(128);
}

}  // namespace

// The two steps worked by hand (x_start, x_end, the 0.9 r pull-back, the search rectangle).
TEST(Roi, TwoStepSchemeOnAKnownMask) {
  cv::Mat mask, depth;
  bar(mask, depth);
  const auto roi = roi_from_mask(mask, depth, 525.0);
  ASSERT_TRUE(roi);
  EXPECT_NEAR(roi->radius_px, 52.5, 1e-9);
  EXPECT_NEAR(roi->centre.x, 102.1455, 1e-3);  // step 2 on rows 50..149
  EXPECT_NEAR(roi->centre.y, 97.2013, 1e-3);
  EXPECT_EQ(roi->rect, cv::Rect(49, 44, 105, 105));
}

TEST(Roi, MovesUpAndLeftToTakeInTheExtremes) {
  cv::Mat mask, depth;
  bar(mask, depth);
  mask(cv::Rect(20, 60, 80, 4)).setTo(128);  // a finger far to the left
  mask(cv::Rect(104, 2, 2, 48)).setTo(128);  // and one far up
  const auto roi = roi_from_mask(mask, depth, 525.0);
  ASSERT_TRUE(roi);
  EXPECT_LE(roi->rect.x, 20);
  EXPECT_LE(roi->rect.y, 2);
}

TEST(Roi, LeftHandIsTheMirror) {
  cv::Mat mask, depth;
  bar(mask, depth);
  mask(cv::Rect(100, 45, 3, 5)).setTo(128);  // asymmetric: one farthest pixel, no tie to break
  cv::Mat mirrored;
  cv::flip(mask, mirrored, 1);
  RoiParameters left;
  left.hand = Handedness::Left;
  const auto right_roi = roi_from_mask(mask, depth, 525.0);
  const auto left_roi = roi_from_mask(mirrored, depth, 525.0, left);
  ASSERT_TRUE(right_roi && left_roi);
  EXPECT_EQ(left_roi->rect.x, 320 - right_roi->rect.x - right_roi->rect.width);
  EXPECT_EQ(left_roi->rect.y, right_roi->rect.y);
  EXPECT_NEAR(left_roi->centre.x, 319 - right_roi->centre.x, 1e-9);
}

TEST(Roi, NoSkinNoRoiAndRoisAreClippedToTheImage) {
  const cv::Mat none(50, 50, CV_8U, cv::Scalar(255)), depth(50, 50, CV_16U, cv::Scalar(800));
  EXPECT_FALSE(roi_from_mask(none, depth, 525.0));
  // A hand in the top-left corner at 0.6 m: r = 0.1 * 525 / 0.6 = 87.5 px, past the border.
  cv::Mat corner(240, 320, CV_8U, cv::Scalar(255));
  corner(cv::Rect(0, 0, 12, 12)).setTo(128);
  const cv::Mat near(240, 320, CV_16U, cv::Scalar(600));
  const auto roi = roi_from_mask(corner, near, 525.0);
  ASSERT_TRUE(roi);
  EXPECT_NEAR(roi->radius_px, 87.5, 1e-9);
  EXPECT_EQ(roi->rect.tl(), cv::Point(0, 0));
  EXPECT_LE(roi->rect.br().x, 320);
  EXPECT_LT(roi->rect.width, 175) << "clipped";
  EXPECT_THROW(roi_from_mask(corner, cv::Mat(10, 10, CV_16U), 525.0), Error);
}

}  // namespace handseg
