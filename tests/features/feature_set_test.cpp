#include "handseg/features/feature_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>

#include "support/test_frames.hpp"

namespace handseg {

TEST(FeatureSet, TheThesisLayout) {
  const HandFeatures features = make_hand_features();
  ASSERT_EQ(features.size(), 229u);
  EXPECT_EQ(features.name(0), "rgb[-1,-1].r");
  EXPECT_EQ(features.name(27), "hsv[-1,-1].h");
  EXPECT_EQ(features.name(54 + 3 * 3 + 1), "lab[0,-1].a");
  EXPECT_EQ(features.name(81), "gabor.s1.o1.re");
  EXPECT_EQ(features.name(128), "gabor.s3.o8.im");
  EXPECT_EQ(features.name(129), "depth.0");
  EXPECT_EQ(features.name(228), "depth.99");
  EXPECT_EQ(features.group_name(60), "lab");
  EXPECT_EQ(features.group_name(100), "gabor");
  std::set<std::string> names;
  for (std::size_t i = 0; i < features.size(); ++i) names.insert(features.name(i));
  EXPECT_EQ(names.size(), 229u);
  EXPECT_EQ(features.index_of("gabor.s2.o3.im"), 81 + 16 + 5);
  EXPECT_THROW(features.index_of("nope"), Error);
  EXPECT_THROW(features.name(229), Error);
}

TEST(FeatureSet, Subsets) {
  const HandFeatures features = make_hand_features();
  const auto depth = features.depth_only();
  ASSERT_EQ(depth.size(), 100u);
  EXPECT_EQ(depth.front(), 129);
  const auto color = features.color_only();
  ASSERT_EQ(color.size(), 129u);
  EXPECT_EQ(color.back(), 128);
  EXPECT_EQ(features.all().size(), 229u);
  // Depth features need no float plane; HSV ones need the HSV planes only.
  EXPECT_EQ(features.planes_needed(depth).count(), 0u);
  std::vector<std::uint16_t> hsv_features(27);
  for (std::size_t i = 0; i < hsv_features.size(); ++i)
    hsv_features[i] = static_cast<std::uint16_t>(27 + i);
  const PlaneMask hsv = features.planes_needed(hsv_features);
  EXPECT_EQ(hsv.count(), 3u);
  EXPECT_TRUE(hsv[plane::hsv] && hsv[plane::hsv + 1] && hsv[plane::hsv + 2]);
}

TEST(FeatureSet, PreparesOnlyTheNeededPlanes) {
  const HandFeatures features = make_hand_features();
  const Frame frame = testing::random_frame(20, 30, 1);
  PreparedFrame prepared;
  features.prepare(frame, features.planes_needed({60, 100}), prepared);
  EXPECT_TRUE(prepared.ready[plane::lab]);
  EXPECT_TRUE(prepared.ready[plane::gabor + 19]);
  EXPECT_FALSE(prepared.ready[plane::rgb]);
  EXPECT_EQ(prepared.ready.count(), 4u);
}

// The one code path: bulk extraction and lazy evaluation give the same bits.
TEST(FeatureSet, BulkAndLazyAreBitIdentical) {
  const HandFeatures features = make_hand_features();
  const Frame frame = testing::random_frame(60, 80, 3, 0.0);
  PreparedFrame prepared;
  const auto all = features.all();
  features.prepare(frame, features.planes_needed(all), prepared, 2);
  Random random(17);
  std::vector<Pixel> pixels;
  for (int i = 0; i < 500; ++i)
    pixels.emplace_back(static_cast<int>(random.below(80)), static_cast<int>(random.below(60)));
  const auto descriptors = features.descriptors(all);
  std::vector<float> bulk(descriptors.size() * pixels.size());
  HandFeatures::extract(prepared, descriptors, pixels, bulk.data(), pixels.size());
  for (int trial = 0; trial < 5000; ++trial) {
    const std::size_t p = random.below(pixels.size()), j = random.below(all.size());
    const float lazy = evaluate(prepared, features.descriptor(all[j]), pixels[p].x, pixels[p].y);
    const float stored = bulk[j * pixels.size() + p];
    ASSERT_EQ(std::memcmp(&lazy, &stored, sizeof(float)), 0) << features.name(all[j]);
  }
}

// The color planes come through a cache of converted colors: every pixel must still hold its
// own color's conversion, with colors that repeat and colors that collide in the cache, also in
// a second frame whose workspace keeps the first frame's caches (with other blocks of rows).
TEST(FeatureSet, ColorPlanesHoldEachPixelsConversion) {
  const HandFeatures features = make_hand_features();
  PreparedFrame prepared;
  for (const int threads : {2, 1}) {
    Frame frame = testing::random_frame(40, 64, static_cast<std::uint64_t>(9 + threads));
    Random random(3);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 64; ++x)
        if (random.below(2) == 0)
          frame.color.at<cv::Vec3b>(y, x) = frame.color.at<cv::Vec3b>(
              static_cast<int>(random.below(40)), static_cast<int>(random.below(8)));
    features.prepare(frame, features.planes_needed(features.all()), prepared, threads);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 64; ++x) {
        const cv::Vec3b c = frame.color.at<cv::Vec3b>(y, x);
        const auto rgb = ColorPatch<RgbSpace>::converted(c),
                   hsv = ColorPatch<HsvSpace>::converted(c),
                   lab = ColorPatch<LabSpace>::converted(c);
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(prepared.planes[plane::rgb + k].at<float>(y, x), rgb[k]) << x << ", " << y;
          ASSERT_EQ(prepared.planes[plane::hsv + k].at<float>(y, x), hsv[k]) << x << ", " << y;
          ASSERT_EQ(prepared.planes[plane::lab + k].at<float>(y, x), lab[k]) << x << ", " << y;
        }
      }
  }
}

// The traversal reads a plane sample's neighbour outside the frame from the planes' border,
// which must hold what evaluate()'s clamp reads: the nearest pixel (cv::BORDER_REPLICATE).
TEST(FeatureSet, PlaneBordersReplicateTheEdge) {
  const HandFeatures features = make_hand_features();
  const Frame frame = testing::random_frame(24, 36, 5);
  for (const cv::Rect area :
       {cv::Rect(0, 0, 36, 24), cv::Rect(0, 0, 10, 7), cv::Rect(20, 15, 16, 9)}) {
    PreparedFrame prepared;
    features.prepare(frame, features.planes_needed(features.all()), prepared, 1, "frame", area);
    for (std::size_t id = 0; id < plane::count; ++id) {
      ASSERT_TRUE(prepared.ready[id]);
      const cv::Mat& bordered = prepared.bordered[id];
      ASSERT_EQ(bordered.size(), cv::Size(36 + 2 * kPlaneBorder, 24 + 2 * kPlaneBorder));
      // Every border pixel whose nearest frame pixel lies in the area equals that pixel.
      for (int y = -kPlaneBorder; y < 24 + kPlaneBorder; ++y)
        for (int x = -kPlaneBorder; x < 36 + kPlaneBorder; ++x) {
          const cv::Point nearest(std::clamp(x, 0, 35), std::clamp(y, 0, 23));
          if (nearest == cv::Point(x, y) || !area.contains(nearest)) continue;
          const float want = prepared.planes[id].at<float>(nearest);
          ASSERT_EQ(bordered.at<float>(y + kPlaneBorder, x + kPlaneBorder), want)
              << "plane " << id << " at (" << x << ", " << y << ") of area " << area;
        }
    }
  }
}

TEST(FeatureSet, RejectsBadFrames) {
  const HandFeatures features = make_hand_features();
  PreparedFrame prepared;
  Frame frame = testing::random_frame(10, 10, 1);
  Frame wrong_type = frame;
  wrong_type.depth.convertTo(wrong_type.depth, CV_32F);
  EXPECT_THROW(features.prepare(wrong_type, PlaneMask(), prepared), Error);
  Frame wrong_size = frame;
  wrong_size.depth = cv::Mat::zeros(9, 10, CV_16UC1);
  try {
    features.prepare(wrong_size, PlaneMask(), prepared, 0, "my.png");
    FAIL() << "a size mismatch must throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("my.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("10x9"), std::string::npos);
  }
  Frame empty = frame;
  empty.color = cv::Mat();
  EXPECT_THROW(features.prepare(empty, PlaneMask(), prepared), Error);
  Frame gray = frame;
  gray.color = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_THROW(features.prepare(gray, PlaneMask(), prepared), Error);
}

}  // namespace handseg
