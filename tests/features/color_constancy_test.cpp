// Shades-of-gray color constancy: a frame under a warm or cool light is balanced back to nearly
// the colors the frame itself is balanced to; a neutral frame is left as it is; the gains are
// clamped; the feature set computes its planes from the balanced colors; bad input is named.

#include <gtest/gtest.h>

#include "handseg/features/color_constancy.hpp"
#include "handseg/features/feature_set.hpp"
#include "support/generated_sessions.hpp"
#include "support/prepared_planes.hpp"
#include "support/error_of.hpp"

namespace handseg {
namespace {

Frame scene_frame() {
  return testing::generated_frame(160, 120, 5);
}

// Mean absolute difference per pixel and channel.
double mean_difference(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3);
}

TEST(ColorConstancy, AFrameUnderAColoredLightIsBalancedBackToItsOwnColors) {
  const Frame f = scene_frame();
  const cv::Mat balanced = balance_colors(f.color, {});
  for (const cv::Scalar& light : {cv::Scalar(0.8, 1.0, 1.15), cv::Scalar(1.15, 1.0, 0.8)}) {
    cv::Mat tinted;
    cv::multiply(f.color, light, tinted);  // B, G, R scaled as a warm or cool light does
    const double before = mean_difference(tinted, f.color);
    const double after = mean_difference(balance_colors(tinted, {}), balanced);
    EXPECT_GT(before, 5.0) << "the light changes the colors";
    EXPECT_LT(after, before / 3) << "light " << light;  // clipping and rounding stay
  }
}

TEST(ColorConstancy, ANeutralFrameKeepsItsColorsAndTheGainsAreClamped) {
  const cv::Mat gray(20, 30, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_EQ(mean_difference(balance_colors(gray, {}), gray), 0.0);
  const cv::Mat black(20, 30, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_EQ(mean_difference(balance_colors(black, {}), black), 0.0);
  const cv::Mat red(20, 30, CV_8UC3, cv::Scalar(10, 100, 200));  // B, G, R
  const std::array<double, 3> gains = shades_of_gray_gains(red, {});
  EXPECT_EQ(gains[0], kMaxColorGain) << "blue, far below the mean, is raised at most 2x";
  EXPECT_NEAR(gains[2], (10 + 100 + 200) / 3.0 / 200, 1e-9) << "red lowered to the mean";
  // The brightness is kept where no gain is clamped: the lights' mean is the same after.
  const Frame f = scene_frame();
  const std::array<double, 3> g = shades_of_gray_gains(f.color, ShadesOfGray{1.0});
  for (const double v : g) ASSERT_GT(v, 1.0 / kMaxColorGain);
  const cv::Scalar before = cv::mean(f.color),
                   after = cv::mean(balance_colors(f.color, ShadesOfGray{1.0}));
  EXPECT_NEAR(after[0] + after[1] + after[2], before[0] + before[1] + before[2], 1.5);
  EXPECT_NEAR(after[0], after[2], 1.0) << "gray world: the channels' means agree";
}

TEST(ColorConstancy, TheFeatureSetsPlanesAreThoseOfTheBalancedFrame) {
  const Frame f = scene_frame();
  HandFeatures balancing = make_hand_features();
  balancing.set_color_constancy(ShadesOfGray{});
  const HandFeatures plain = make_hand_features();
  Frame balanced = f;
  balanced.color = balance_colors(f.color, {});
  const PlaneMask planes = plain.planes_needed(plain.all());
  PreparedFrame a, b, c;
  balancing.prepare(f, planes, a);
  plain.prepare(balanced, planes, b);
  plain.prepare(f, planes, c);
  const testing::PlanesCompared planes_compared = testing::expect_planes_equal(a, b, c);
  EXPECT_GT(planes_compared.compared, 0);
  EXPECT_GT(planes_compared.changed, 0)
      << "a test that can fail: balancing changes the color planes";
}

TEST(ColorConstancy, BadInputIsNamed) {
  const cv::Mat gray(4, 4, CV_8UC1, cv::Scalar(9));
  EXPECT_NE(testing::error_of([&] { balance_colors(gray, {}); }).find("8-bit BGR"),
            std::string::npos);
  const cv::Mat color(4, 4, CV_8UC3, cv::Scalar(9, 9, 9));
  EXPECT_NE(testing::error_of([&] { balance_colors(color, ShadesOfGray{0.5}); }).find("norm p"),
            std::string::npos);
  EXPECT_FALSE(is_valid_shades_of_gray(ShadesOfGray{std::nan("")}));
  EXPECT_TRUE(is_valid_shades_of_gray(ShadesOfGray{1.0}));
}

}  // namespace
}  // namespace handseg
