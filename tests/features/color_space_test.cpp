#include "handseg/features/color_space.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "handseg/features/color_patch.hpp"
#include "support/test_frames.hpp"

namespace handseg {

// Appendix A, Table A.1: RGB -> HSV of the marked color points (greys: H = 0 by our rule).
TEST(HsvSpace, MatchesTableA1) {
  struct Row {
    double r, g, b, h, s, v;
  };
  const Row rows[] = {
      {0.00, 0.00, 0.00, 0.0, 0.00, 0.00},     {1.00, 0.00, 0.00, 0.0 / 6, 1.00, 1.00},
      {1.00, 1.00, 0.00, 1.0 / 6, 1.00, 1.00}, {0.00, 1.00, 0.00, 2.0 / 6, 1.00, 1.00},
      {0.00, 1.00, 1.00, 3.0 / 6, 1.00, 1.00}, {0.00, 0.00, 1.00, 4.0 / 6, 1.00, 1.00},
      {1.00, 0.00, 1.00, 5.0 / 6, 1.00, 1.00}, {1.00, 1.00, 1.00, 0.0, 0.00, 1.00},
      {0.50, 0.50, 0.50, 0.0, 0.00, 0.50},     {0.25, 0.00, 0.00, 0.00, 1.00, 0.25},
      {0.50, 0.00, 0.00, 0.00, 1.00, 0.50},    {0.75, 0.00, 0.00, 0.00, 1.00, 0.75},
      {1.00, 0.50, 0.50, 0.00, 0.50, 1.00},
  };
  for (const Row& row : rows) {
    const ColorTriplet hsv = HsvSpace::convert(row.r, row.g, row.b);
    EXPECT_NEAR(hsv[0], row.h, 1e-12) << row.r << " " << row.g << " " << row.b;
    EXPECT_NEAR(hsv[1], row.s, 1e-12);
    EXPECT_NEAR(hsv[2], row.v, 1e-12);
  }
}

// Appendix A, Table A.2: RGB -> XYZ and chromaticity (x, y), to the table's 4 decimals.
TEST(LabSpace, XyzMatchesTableA2) {
  struct Row {
    double r, g, b, X, Y, Z, x, y;
  };
  const Row rows[] = {
      {1, 0, 0, 0.4125, 0.2127, 0.0193, 0.6400, 0.3300},
      {1, 1, 0, 0.7700, 0.9278, 0.1385, 0.4193, 0.5052},
      {0, 1, 0, 0.3576, 0.7152, 0.1192, 0.3000, 0.6000},
      {0, 1, 1, 0.5380, 0.7873, 1.0694, 0.2247, 0.3288},
      {0, 0, 1, 0.1804, 0.0722, 0.9502, 0.1500, 0.0600},
      {1, 0, 1, 0.5929, 0.2848, 0.9696, 0.3209, 0.1542},
      {1, 1, 1, 0.9505, 1.0000, 1.0888, 0.3127, 0.3290},
  };
  for (const Row& row : rows) {
    const ColorTriplet xyz = rgb_to_xyz(row.r, row.g, row.b);
    const double sum = xyz[0] + xyz[1] + xyz[2];
    EXPECT_NEAR(xyz[0], row.X, 6e-5);
    EXPECT_NEAR(xyz[1], row.Y, 6e-5);
    EXPECT_NEAR(xyz[2], row.Z, 6e-5);
    EXPECT_NEAR(xyz[0] / sum, row.x, 6e-5);
    EXPECT_NEAR(xyz[1] / sum, row.y, 6e-5);
  }
  const ColorTriplet black = rgb_to_xyz(0, 0, 0);
  EXPECT_EQ(black[0] + black[1] + black[2], 0.0);
}

TEST(LabSpace, KnownValuesAndLStarFromY) {
  // White is the reference white: L* = 100, a* = b* = 0.
  const ColorTriplet white = LabSpace::convert(1, 1, 1);
  EXPECT_NEAR(white[0], 100.0, 1e-9);
  EXPECT_NEAR(white[1], 0.0, 1e-9);
  EXPECT_NEAR(white[2], 0.0, 1e-9);
  // Linear red: the textbook CIELAB of sRGB red (53.24, 80.09, 67.20).
  const ColorTriplet red = LabSpace::convert(1, 0, 0);
  EXPECT_NEAR(red[0], 53.24, 0.01);
  EXPECT_NEAR(red[1], 80.09, 0.01);
  EXPECT_NEAR(red[2], 67.20, 0.01);
  // L* depends on Y alone (the (2.9) typo would make it follow X): blue has X > Y.
  const ColorTriplet blue = LabSpace::convert(0, 0, 1);
  EXPECT_NEAR(blue[0], 116.0 * std::cbrt(0.072169) - 16.0, 1e-9);
  // Dark colors take the linear branch of (2.8).
  const ColorTriplet dark = LabSpace::convert(0.002, 0.002, 0.002);
  EXPECT_NEAR(dark[0], 116.0 * (903.3 * 0.002 + 16.0) / 116.0 - 16.0, 1e-9);
}

// OpenCV's linear-RGB CIELAB (COLOR_LBGR2Lab on floats) is the same transform.
TEST(LabSpace, AgreesWithOpenCvLinearLab) {
  const Frame frame = testing::random_frame(8, 8, 11);
  cv::Mat bgr, lab;
  frame.color.convertTo(bgr, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(bgr, lab, cv::COLOR_LBGR2Lab);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const cv::Vec3b c = frame.color.at<cv::Vec3b>(y, x);
      const ColorTriplet ours = LabSpace::convert(c[2] / 255.0, c[1] / 255.0, c[0] / 255.0);
      const cv::Vec3f theirs = lab.at<cv::Vec3f>(y, x);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(ours[k], theirs[k], 0.05);
    }
}

// Patch order (3.11) and border replication, read back through descriptors.
TEST(ColorPatch, OrderAndBorder) {
  const Frame frame = testing::random_frame(5, 6, 4);
  PreparedFrame prepared;
  prepared.rows = 5;
  prepared.cols = 6;
  PlaneMask all;
  all.set();
  ColorPatch<RgbSpace> patch;
  patch.prepare(frame, all, prepared, 1);
  EXPECT_EQ(patch.name(0), "rgb[-1,-1].r");
  EXPECT_EQ(patch.name(13), "rgb[0,0].g");
  EXPECT_EQ(patch.name(26), "rgb[1,1].b");
  EXPECT_EQ(patch.name(5), "rgb[-1,0].b");  // position 1 of the top row, channel 2
  auto channel = [&](int y, int x, int c) {
    return frame.color.at<cv::Vec3b>(y, x)[2 - c] / 255.0;
  };
  for (std::size_t i = 0; i < 27; ++i) {
    const int dy = static_cast<int>(i / 9) - 1, dx = static_cast<int>((i / 3) % 3) - 1,
              c = static_cast<int>(i % 3);
    EXPECT_FLOAT_EQ(evaluate(prepared, patch.descriptor(i), 3, 2),
                    static_cast<float>(channel(2 + dy, 3 + dx, c)));
    // Corner (0, 0): offsets outside replicate the border pixel.
    EXPECT_FLOAT_EQ(evaluate(prepared, patch.descriptor(i), 0, 0),
                    static_cast<float>(channel(std::max(0, dy), std::max(0, dx), c)));
  }
}

}  // namespace handseg
