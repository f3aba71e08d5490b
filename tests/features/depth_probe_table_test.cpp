#include "handseg/features/depth_probe_table.hpp"

#include <gtest/gtest.h>

#include "handseg/features/feature_set.hpp"
#include "support/test_frames.hpp"

namespace handseg {
namespace {

// Probe pairs of every kind the table must get right: the thesis's draw, shifts far beyond the
// frame (clamped), the pixel itself, and quotients exactly half-way between two shifts.
std::vector<FeatureDescriptor> probe_features() {
  DepthDifference::Parameters p;
  p.count = 60;
  p.distribution = OffsetDistribution::Uniform210;
  std::vector<FeatureDescriptor> features;
  const DepthDifference drawn(p);
  for (std::size_t k = 0; k < drawn.size(); ++k) features.push_back(drawn.descriptor(k));
  FeatureDescriptor far = features[0];
  far.u[0] = 9000.f;
  far.u[1] = -9000.f;
  far.v[0] = -300.f;
  features.push_back(far);
  FeatureDescriptor half = features[1];
  half.u[0] = 0.25f;  // 0.5 px at 0.5 m
  half.u[1] = -0.75f;
  half.v[0] = half.v[1] = 0.f;
  features.push_back(half);
  return features;
}

TEST(DepthProbeTable, EqualsEvaluateOnEveryPixelOfTheArea) {
  Frame frame = testing::random_frame(60, 80, 5, 0.15);
  // Close pixels make large shifts; 500 mm makes the half-way quotients above.
  frame.depth.at<std::uint16_t>(10, 10) = 11;
  frame.depth.at<std::uint16_t>(30, 40) = 500;
  frame.depth.at<std::uint16_t>(0, 79) = 500;
  PreparedFrame prepared;
  make_hand_features().prepare(frame, PlaneMask(), prepared);
  const std::vector<FeatureDescriptor> features = probe_features();
  DepthProbeTable table;
  std::size_t compared = 0;
  for (const cv::Rect area : {cv::Rect(0, 0, 80, 60), cv::Rect(5, 7, 41, 30)}) {
    table.prepare(prepared, features, area, 2);
    EXPECT_GT(table.distinct_depths(), 100u);
    for (int y = area.y; y < area.y + area.height; ++y)
      for (int x = area.x; x < area.x + area.width; ++x) {
        const std::uint16_t d = frame.depth.at<std::uint16_t>(y, x);
        if (!is_valid_depth(d)) continue;
        for (std::size_t k = 0; k < features.size(); ++k) {
          ASSERT_EQ(table.value(k, x, y, table.shifts_of(d)), evaluate(prepared, features[k], x, y))
              << "feature " << k << " at (" << x << ", " << y << "), depth " << d;
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 100000u);
}

TEST(DepthProbeTable, RefusesAFeatureThatIsNotADepthFeature) {
  const Frame frame = testing::random_frame(8, 8, 1);
  PreparedFrame prepared;
  make_hand_features().prepare(frame, PlaneMask(), prepared);
  DepthProbeTable table;
  EXPECT_THROW(table.prepare(prepared, {FeatureDescriptor{}}, cv::Rect(0, 0, 8, 8), 1), Error);
}

}  // namespace
}  // namespace handseg
