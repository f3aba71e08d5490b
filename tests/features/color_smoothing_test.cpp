// Color smoothing before the planes: the feature set's planes are those of the smoothed frame,
// an area's equal the whole frame's inside it, and a sigma outside 0..16 px is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handseg/features/color_smoothing.hpp"
#include "handseg/features/feature_set.hpp"
#include "support/generated_sessions.hpp"
#include "support/prepared_planes.hpp"
#include "support/error_of.hpp"

namespace handseg {
namespace {

Frame scene_frame() {
  return testing::generated_frame(160, 120, 5);
}

TEST(ColorSmoothing, TheFeatureSetsPlanesAreThoseOfTheSmoothedFrame) {
  const Frame f = scene_frame();
  const HandFeatures smoothing = make_hand_features({}, DepthDifference(), {}, std::nullopt, 2.0);
  const HandFeatures plain = make_hand_features();
  Frame smoothed = f;
  smoothed.color = cv::Mat();  // not f's pixels, which the blur would overwrite
  cv::GaussianBlur(f.color, smoothed.color, cv::Size(), 2.0);
  const PlaneMask planes = plain.planes_needed(plain.all());
  PreparedFrame a, b, c;
  smoothing.prepare(f, planes, a);
  plain.prepare(smoothed, planes, b);
  plain.prepare(f, planes, c);
  const testing::PlanesCompared planes_compared = testing::expect_planes_equal(a, b, c);
  EXPECT_GT(planes_compared.compared, 0);
  EXPECT_EQ(planes_compared.changed, planes_compared.compared)
      << "smoothing changes every color and texture plane";
}

TEST(ColorSmoothing, AnAreasPlanesEqualTheWholeFramesInsideIt) {
  const Frame f = scene_frame();
  const HandFeatures smoothing = make_hand_features({}, DepthDifference(), {}, std::nullopt, 3.0);
  const PlaneMask planes = smoothing.planes_needed(smoothing.all());
  const cv::Rect area(50, 30, 40, 35);
  PreparedFrame whole, part;
  smoothing.prepare(f, planes, whole);
  smoothing.prepare(f, planes, part, 0, "frame", area);
  for (std::size_t id = 0; id < whole.planes.size(); ++id) {
    if (!whole.ready[id]) continue;
    ASSERT_TRUE(part.ready[id]);
    // The color planes exactly; the Gabor planes of an area come from a transform of the area
    // alone, equal to the whole frame's up to its rounding.
    const double tolerance = id >= plane::gabor && id < plane::gabor + GaborBank::kSize ? 1e-3 : 0;
    EXPECT_LE(cv::norm(whole.planes[id](area), part.planes[id](area), cv::NORM_INF), tolerance)
        << "plane " << id;
  }
}

TEST(ColorSmoothing, ASigmaOutsideTheRangeIsRefused) {
  HandFeatures set = make_hand_features();
  for (const double sigma : {-0.5, 16.5, std::nan("")})
    EXPECT_NE(
        testing::error_of([&] { set.set_color_smoothing(sigma); }).find("is not within 0..16"),
        std::string::npos)
        << sigma;
  set.set_color_smoothing(0.0);
  EXPECT_EQ(set.color_smoothing(), 0.0);
}

}  // namespace
}  // namespace handseg
