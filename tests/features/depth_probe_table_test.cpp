#include "features/depth_probe_table.hpp"

#include <gtest/gtest.h>

#include <string>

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

// A row at a time, with every kernel this CPU runs, into a column-major table with its rows in
// another order: the values of value(), on runs of neighbouring pixels and on rows with holes.
TEST(DepthProbeTable, EveryKernelsRowsEqualValue) {
  Frame frame = testing::random_frame(60, 80, 6, 0.15);
  frame.depth.at<std::uint16_t>(10, 10) = 11;
  frame.depth.at<std::uint16_t>(30, 40) = 500;
  PreparedFrame prepared;
  make_hand_features().prepare(frame, PlaneMask(), prepared);
  const std::vector<FeatureDescriptor> features = probe_features();
  const std::size_t F = features.size(), stride = 96;  // more pixels than a row holds
  std::vector<std::uint16_t> out_rows(F);
  for (std::size_t k = 0; k < F; ++k) out_rows[k] = static_cast<std::uint16_t>(F - 1 - k);
  DepthProbeTable table;
  const cv::Rect area(0, 0, 80, 60);
  table.prepare(prepared, features, area, 2);
  int kernels = 0;
  for (const auto kernel :
       {detail::SimdLevel::None, detail::SimdLevel::Avx2, detail::SimdLevel::Avx512}) {
    if (static_cast<int>(kernel) > static_cast<int>(detail::best_simd_level())) continue;
    table.select_simd(kernel);
    ++kernels;
    for (int y = 0; y < area.height; ++y) {
      const std::uint16_t* depth = frame.depth.ptr<std::uint16_t>(y);
      std::vector<std::int32_t> xs;
      for (int x = 0; x < area.width; ++x)
        if (is_valid_depth(depth[x])) xs.push_back(x);
      for (const std::size_t n :
           {xs.size(), std::min<std::size_t>(xs.size(), 13)}) {  // 13: partial registers
        std::vector<float> out(F * stride, -1.f);
        table.values_of_row(xs.data(), n, y, depth, out_rows.data(), out.data(), stride);
        for (std::size_t k = 0; k < F; ++k)
          for (std::size_t i = 0; i < stride; ++i) {
            const float expected =
                i < n ? table.value(k, xs[i], y, table.shifts_of(depth[xs[i]])) : -1.f;
            ASSERT_EQ(out[out_rows[k] * stride + i], expected)
                << "kernel " << int(kernel) << ", feature " << k << ", pixel " << i << " of row "
                << y;
          }
      }
    }
  }
  EXPECT_GE(kernels, 1);
}

// The rows of earlier frames are kept (the second frame adds only its new depths) and stay
// right; other features, or another frame size, start the table again.
TEST(DepthProbeTable, KeepsItsRowsFromFrameToFrameWhileTheFeaturesStay) {
  const std::vector<FeatureDescriptor> features = probe_features();
  const std::vector<FeatureDescriptor> others = [&] {
    std::vector<FeatureDescriptor> o = features;
    for (FeatureDescriptor& f : o) f.u[0] *= 2.f;
    return o;
  }();
  struct Step {
    int seed, cols;
    const std::vector<FeatureDescriptor>* features;
    bool kept;  // whether the table keeps the rows of the step before
  };
  DepthProbeTable table;
  std::size_t before = 0;
  for (const Step& step : {Step{7, 80, &features, false}, Step{8, 80, &features, true},
                           Step{8, 80, &others, false}, Step{9, 90, &others, false}}) {
    SCOPED_TRACE("seed " + std::to_string(step.seed));
    const Frame frame = testing::random_frame(60, step.cols, step.seed, 0.15);
    PreparedFrame prepared;
    make_hand_features().prepare(frame, PlaneMask(), prepared);
    table.prepare(prepared, *step.features, cv::Rect(0, 0, step.cols, 60), 2);
    std::size_t depths = 0;
    std::vector<bool> seen(65536);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < step.cols; ++x) {
        const std::uint16_t d = frame.depth.at<std::uint16_t>(y, x);
        if (!is_valid_depth(d)) continue;
        depths += !seen[d];
        seen[d] = true;
        for (std::size_t k = 0; k < step.features->size(); ++k)
          ASSERT_EQ(table.value(k, x, y, table.shifts_of(d)),
                    evaluate(prepared, (*step.features)[k], x, y))
              << "feature " << k << " at (" << x << ", " << y << ")";
      }
    if (step.kept) {  // the earlier frame's depths and this one's new ones
      EXPECT_GT(table.distinct_depths(), depths);
      EXPECT_GT(table.distinct_depths(), before);
    } else {  // a new table: this frame's depths alone
      EXPECT_EQ(table.distinct_depths(), depths);
    }
    before = table.distinct_depths();
  }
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
