// The depth's offset against the color: found on a frame whose depth was moved against its color,
// not told on a frame without depth edges, turned into the shift that brings it back into a
// registration's range; the range of a set of offsets; the depth moved with nothing coming in.

#include <gtest/gtest.h>

#include "handseg/features/depth_difference.hpp"
#include "handseg/features/depth_registration.hpp"
#include "support/error_of.hpp"

namespace handseg {
namespace {

// A textured wall at 2 m with two boxes in front of it at 0.8 and 1.2 m, their depth moved by
// `offset` against their color.
Frame boxes_frame(cv::Point offset, double fx = kReferenceFocalPx) {
  Frame f;
  f.color = cv::Mat(120, 160, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(f.color, cv::RNG::UNIFORM, cv::Scalar::all(90), cv::Scalar::all(110));
  f.depth = cv::Mat(120, 160, CV_16UC1, cv::Scalar(2000));
  const cv::Rect near(40, 30, 50, 40), middle(100, 60, 35, 45);
  f.color(near).setTo(cv::Scalar(200, 180, 170));
  f.color(middle).setTo(cv::Scalar(40, 60, 90));
  f.depth(near + offset).setTo(800);
  f.depth(middle + offset).setTo(1200);
  f.intrinsics = Intrinsics::with_focal_length(fx);
  return f;
}

TEST(DepthRegistration, TheOffsetOfDepthMovedAgainstItsColorIsFound) {
  for (const cv::Point offset : {cv::Point(0, 0), cv::Point(3, -2), cv::Point(-5, 4)}) {
    const auto o = estimate_depth_offset(boxes_frame(offset), kReferenceFocalPx);
    ASSERT_TRUE(o) << offset;
    EXPECT_EQ(cv::Point(o->dx, o->dy), offset);
    EXPECT_GE(o->contrast, kMinDepthOffsetContrast);
    EXPECT_GE(o->edge_pixels, kMinDepthEdgePixels);
  }
}

TEST(DepthRegistration, AFrameWithoutDepthEdgesOrWithoutTheirColorEdgesTellsNothing) {
  Frame flat = boxes_frame({0, 0});
  flat.depth.setTo(2000);
  EXPECT_FALSE(estimate_depth_offset(flat, kReferenceFocalPx));
  Frame plain = boxes_frame({0, 0});
  plain.color.setTo(cv::Scalar(100, 100, 100));  // edges in depth, none in the color
  EXPECT_FALSE(estimate_depth_offset(plain, kReferenceFocalPx));
}

TEST(DepthRegistration, TheShiftBringsTheDepthBackToTheNearestEdgeOfTheRange) {
  const Frame f = boxes_frame({3, -2});
  EXPECT_EQ(registration_shift(f, {0, 0, 0, 0}, kReferenceFocalPx), cv::Point(-3, 2));
  EXPECT_EQ(registration_shift(f, {-1, 4, -3, 1}, kReferenceFocalPx), cv::Point(0, 0));
  EXPECT_EQ(registration_shift(f, {0, 1, -1, 0}, kReferenceFocalPx), cv::Point(-2, 1));
  // The range is at the reference focal length: at twice the focal length its 1 px is 2.
  EXPECT_EQ(registration_shift(boxes_frame({3, -2}, 2 * kReferenceFocalPx), {0, 1, -1, 0},
                               kReferenceFocalPx),
            cv::Point(-1, 0));
  const Frame moved_back{f.color, shifted_depth(f.depth, {-3, 2}), f.intrinsics};
  const auto o = estimate_depth_offset(moved_back, kReferenceFocalPx);
  ASSERT_TRUE(o);
  EXPECT_EQ(cv::Point(o->dx, o->dy), cv::Point(0, 0));
}

TEST(DepthRegistration, TheRangeOfOffsetsIsTheirTenthToNinetiethPercentile) {
  std::vector<cv::Point> offsets(9, cv::Point(2, -1));
  EXPECT_FALSE(registration_of(offsets)) << "fewer than 10 frames say nothing";
  for (int k = 0; k < 11; ++k) offsets.emplace_back(k % 3, -(k % 2));
  offsets.emplace_back(8, 8);  // two frames far off: beyond the 90th percentile
  offsets.emplace_back(7, 7);
  const auto r = registration_of(offsets);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->min_dx, 0);
  EXPECT_EQ(r->max_dx, 2);
  EXPECT_EQ(r->min_dy, -1);
  EXPECT_EQ(r->max_dy, 0);
  EXPECT_TRUE(is_valid_depth_registration(*r));
  EXPECT_FALSE(is_valid_depth_registration({1, 0, 0, 0}));
  EXPECT_FALSE(is_valid_depth_registration({0, kDepthOffsetSearchPx + 1, 0, 0}));
}

TEST(DepthRegistration, MovedDepthGetsNoneFromTheBorder) {
  cv::Mat depth(4, 5, CV_16UC1, cv::Scalar(1000));
  depth.at<std::uint16_t>(1, 1) = 700;
  const cv::Mat moved = shifted_depth(depth, {2, 1});
  EXPECT_EQ(moved.at<std::uint16_t>(2, 3), 700);
  EXPECT_EQ(moved.at<std::uint16_t>(0, 4), 0);
  EXPECT_EQ(moved.at<std::uint16_t>(3, 1), 0);
  EXPECT_EQ(moved.at<std::uint16_t>(3, 4), 1000);
}

TEST(DepthRegistration, BadInputIsNamed) {
  Frame f = boxes_frame({0, 0});
  f.intrinsics = {};
  EXPECT_NE(testing::error_of([&] {
              estimate_depth_offset(f, kReferenceFocalPx);
            }).find("focal length is unknown"),
            std::string::npos);
  f = boxes_frame({0, 0});
  f.depth = cv::Mat(10, 10, CV_16UC1, cv::Scalar(1000));
  EXPECT_NE(
      testing::error_of([&] { estimate_depth_offset(f, kReferenceFocalPx); }).find("of one size"),
      std::string::npos);
}

}  // namespace
}  // namespace handseg
