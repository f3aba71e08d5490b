#include "handseg/features/depth_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "handseg/core/random.hpp"
#include "features/depth_probe_table.hpp"
#include "handseg/features/feature_set.hpp"
#include "support/test_frames.hpp"

namespace handseg {

TEST(DepthDifference, HalfThePairsCompareWithThePixelItself) {
  DepthDifference depth;
  ASSERT_EQ(depth.size(), 100u);
  int zero = 0;
  for (const auto& p : depth.pairs()) {
    const bool u_zero = p.u[0] == 0.f && p.u[1] == 0.f, v_zero = p.v[0] == 0.f && p.v[1] == 0.f;
    EXPECT_FALSE(u_zero && v_zero);
    zero += u_zero || v_zero;
  }
  EXPECT_EQ(zero, 50);
}

TEST(DepthDifference, ReproducibleFromTheSeed) {
  DepthDifference::Parameters p;
  const auto a = DepthDifference::draw(p), b = DepthDifference::draw(p);
  p.seed += 1;
  const auto c = DepthDifference::draw(p);
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].u[0], b[k].u[0]);
    EXPECT_EQ(a[k].v[1], b[k].v[1]);
    differs |= a[k].u[0] != c[k].u[0];
  }
  EXPECT_TRUE(differs);
}

TEST(DepthDifference, TheThreeDistributions) {
  for (auto distribution : {OffsetDistribution::Normal35, OffsetDistribution::Normal70,
                            OffsetDistribution::Uniform210}) {
    DepthDifference::Parameters p;
    p.count = 4000;
    p.distribution = distribution;
    double sum_sq = 0, largest = 0;
    int n = 0;
    for (const auto& pair : DepthDifference::draw(p))
      for (float c : {pair.u[0], pair.u[1], pair.v[0], pair.v[1]})
        if (c != 0.f) {
          sum_sq += double(c) * c;
          largest = std::max(largest, std::abs(double(c)));
          ++n;
        }
    const double sd = std::sqrt(sum_sq / n);
    if (distribution == OffsetDistribution::Normal35) {
      EXPECT_NEAR(sd, 35.0, 1.5);
    } else if (distribution == OffsetDistribution::Normal70) {
      EXPECT_NEAR(sd, 70.0, 3.0);
    } else {
      EXPECT_NEAR(sd, 210.0 / std::sqrt(3.0), 5.0);
      EXPECT_LE(largest, 210.0);
    }
  }
  EXPECT_EQ(offset_distribution_from_string("normal70"), OffsetDistribution::Normal70);
  EXPECT_THROW(offset_distribution_from_string("gauss"), Error);
}

// (3.19) by hand on a tiny depth map, with out-of-image and invalid probes reading the maximum.
TEST(DepthDifference, FormulaOnAHandMadeFrame) {
  Frame frame;
  frame.color = cv::Mat(3, 4, CV_8UC3, cv::Scalar::all(0));
  frame.depth = (cv::Mat_<std::uint16_t>(3, 4) << 1000, 1100, 1200, 1300,  //
                 500, 600, 5, 800,                                         //
                 900, 950, 990, 2000);
  PreparedFrame prepared;
  make_hand_features().prepare(frame, PlaneMask(), prepared);
  EXPECT_EQ(prepared.max_depth, 2000);
  FeatureDescriptor d;
  d.kind = FeatureDescriptor::Kind::DepthDifference;
  // Pixel (1, 1), depth 0.6 m: u = (0.6, 0) px*m -> +1 column; v = (0, -0.6) -> one row up.
  d.u[0] = 0.6f;
  d.v[1] = -0.6f;
  EXPECT_EQ(evaluate(prepared, d, 1, 1), float(2000 - 1100));  // (2, 1) is invalid: max depth
  // u: 1.4 rounds to 1 (invalid probe); v: -2 columns, outside the image: both read the maximum.
  d.u[0] = 0.84f;
  d.u[1] = 0.f;
  d.v[0] = -1.2f;
  d.v[1] = 0.f;
  EXPECT_EQ(evaluate(prepared, d, 1, 1), float(2000 - 2000));
  // Pixel (3, 2), depth 2 m: u = (-2, -2) -> (-1, -1) -> (2, 1) invalid -> 2000; v = 0 -> itself.
  d.u[0] = d.u[1] = -2.f;
  d.v[0] = d.v[1] = 0.f;
  EXPECT_EQ(evaluate(prepared, d, 3, 2), 0.f);
  d.u[0] = d.u[1] = -4.f;  // -> (-2, -2) -> (1, 0) = 1100
  EXPECT_EQ(evaluate(prepared, d, 3, 2), float(1100 - 2000));
  // A pixel with invalid depth has no depth features.
  EXPECT_TRUE(std::isnan(evaluate(prepared, d, 2, 1)));
}

// With a floor, missing probes read at least the floor: behind a range filter the frame's
// maximum depth is just behind the hand, and the table gives what evaluate() gives.
TEST(DepthDifference, AFloorForMissingProbes) {
  Frame frame;
  frame.color = cv::Mat(3, 4, CV_8UC3, cv::Scalar::all(0));
  frame.depth = (cv::Mat_<std::uint16_t>(3, 4) << 500, 520, 0, 0,  //
                 510, 600, 0, 0,                                   //
                 0, 0, 0, 700);
  frame.intrinsics = Intrinsics::with_focal_length(525);
  DepthDifference::Parameters p;
  p.missing_depth_floor_mm = 4000;
  FeatureDescriptor d;
  d.kind = FeatureDescriptor::Kind::DepthDifference;
  d.u[0] = 0.6f;  // pixel (1, 1) at 0.6 m: one column right, (2, 1), which has no depth
  for (const std::uint16_t floor : {std::uint16_t{0}, std::uint16_t{4000}, std::uint16_t{300}}) {
    p.missing_depth_floor_mm = floor;
    PreparedFrame prepared;
    make_hand_features(GaborBank::Parameters{}, DepthDifference(p))
        .prepare(frame, PlaneMask(), prepared);
    const float expected_far = floor > 700 ? floor : 700;
    EXPECT_EQ(prepared.max_depth, expected_far);
    EXPECT_EQ(evaluate(prepared, d, 1, 1), expected_far - 600.f) << floor;
    DepthProbeTable table;
    table.prepare(prepared, {d}, cv::Rect(0, 0, 4, 3), 1);
    float value = 0;
    const std::int32_t x = 1;
    const std::uint16_t used = 0;
    table.values_of_row(&x, 1, 1, frame.depth.ptr<std::uint16_t>(1), &used, &value, 1);
    EXPECT_EQ(value, expected_far - 600.f) << "the probe table, floor " << floor;
  }
}

// Shotton's normalisation: a sphere moved along the optical axis shrinks in the image but keeps
// its depth features (probes scale with 1/d), up to pixel and millimetre rounding. Probes near
// the sphere's limb, where a pixel of rounding is a large step in depth, are left out.
TEST(DepthDifference, InvariantToDistanceAlongTheOpticalAxis) {
  const HandFeatures features = make_hand_features();
  const double radius = 200.0, near_centre = 1500.0, far_centre = 3000.0;
  const Frame near_frame = testing::sphere_frame(481, 641, radius, near_centre);
  const Frame far_frame = testing::sphere_frame(481, 641, radius, far_centre);
  PreparedFrame near_prepared, far_prepared;
  features.prepare(near_frame, PlaneMask(), near_prepared);
  features.prepare(far_frame, PlaneMask(), far_prepared);
  const auto& depth = features.get<DepthDifference>();
  int compared = 0, unnormalised_breaks = 0;
  for (int offset : {0, 12, -12}) {
    // The same surface point: lateral position offset * z / f is kept.
    const int xn = 320 + offset, yn = 240;
    const double zn = near_frame.depth.at<std::uint16_t>(yn, xn);
    const int xf = 320 +
                   static_cast<int>(std::lround(offset * zn / (zn + far_centre - near_centre))),
              yf = 240;
    auto on_cap = [&](const PreparedFrame& f, int x, int y, double centre) {
      return x >= 0 && y >= 0 && x < f.cols && y < f.rows && f.depth_valid(x, y) &&
             f.depth.at<std::uint16_t>(y, x) < centre - 0.6 * radius;
    };
    for (std::size_t k = 0; k < depth.size(); ++k) {
      const FeatureDescriptor d = depth.descriptor(k);
      bool usable = true;
      for (auto [f, x, y, centre] :
           {std::tuple<const PreparedFrame*, int, int, double>{&near_prepared, xn, yn, near_centre},
            {&far_prepared, xf, yf, far_centre}}) {
        const std::uint16_t dx = f->depth.at<std::uint16_t>(y, x);
        for (const float* o : {d.u, d.v})
          usable &= on_cap(*f, x + probe_shift(o[0], dx), y + probe_shift(o[1], dx), centre);
      }
      if (!usable) continue;
      ++compared;
      // Pixel rounding and the sphere's curvature leave a few percent (the probes land at
      // u / d(x) * d(probe) metres, not exactly u).
      const float near_value = evaluate(near_prepared, d, xn, yn),
                  far_value = evaluate(far_prepared, d, xf, yf);
      EXPECT_NEAR(near_value, far_value, 3.0 + 0.15 * std::abs(near_value)) << k << " " << offset;
      // Control: the near frame's pixel shifts used unscaled in the far frame break that tolerance.
      const std::uint16_t dn = near_frame.depth.at<std::uint16_t>(yn, xn);
      const int fixed =
          probe_depth(far_prepared, xf + probe_shift(d.u[0], dn), yf + probe_shift(d.u[1], dn)) -
          probe_depth(far_prepared, xf + probe_shift(d.v[0], dn), yf + probe_shift(d.v[1], dn));
      unnormalised_breaks += std::abs(near_value - fixed) > 3.0 + 0.15 * std::abs(near_value);
    }
  }
  EXPECT_GT(unnormalised_breaks, compared * 3 / 4);
  EXPECT_GT(compared, 100);
}

TEST(DepthDifference, InlineRoundingEqualsLround) {
  // probe_shift rounds without calling the library; it must agree with std::lround everywhere,
  // the half-way quotients included (offsets that are exact multiples of d / 2000).
  Random random(3);
  std::size_t checked = 0;
  for (int d = 11; d <= 12000; d += 1) {
    const double metres = d / 1000.0;
    const float offsets[] = {0.f,
                             0.25f,
                             -0.25f,
                             static_cast<float>(metres / 2),
                             static_cast<float>(-metres / 2),
                             static_cast<float>(1.5 * metres),
                             static_cast<float>(-2.5 * metres),
                             static_cast<float>(random.normal() * 70),
                             static_cast<float>(random.normal() * 210)};
    for (const float o : offsets) {
      const int expected = static_cast<int>(std::lround(static_cast<double>(o) / (d / 1000.0)));
      ASSERT_EQ(probe_shift(o, static_cast<std::uint16_t>(d)), expected)
          << "offset " << o << " depth " << d;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000u);
}

}  // namespace handseg
