// Anchoring a no-depth forest's votes on the hand pixels that have depth, and the least surface
// with depth of any region: the mask rule, and the votes whose every threshold gives the kept
// mask at that threshold.

#include "segment/no_depth_anchor.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "handseg/core/random.hpp"

namespace handseg {
namespace {

using detail::AnchorCamera;

// At 1 m with a focal length of 100 px a pixel covers 1 cm^2.
constexpr AnchorCamera kCamera{100.0, 100.0, 6.0};

TEST(NoDepthAnchor, KeepsNoDepthPixelsOnlyInRegionsWithEnoughHandWithDepth) {
  cv::Mat mask(20, 30, CV_8U, cv::Scalar(0)), depth(20, 30, CV_16U, cv::Scalar(0));
  mask(cv::Rect(2, 2, 10, 6)).setTo(255);   // a hand: 3x2 = 6 cm^2 with depth, 54 px without
  depth(cv::Rect(2, 2, 3, 2)).setTo(1000);  // its back has depth
  mask(cv::Rect(20, 2, 6, 6)).setTo(255);   // skin elsewhere: no depth at all
  mask(cv::Rect(2, 12, 10, 6)).setTo(255);  // too little hand with depth: 5 cm^2
  depth(cv::Rect(2, 12, 5, 1)).setTo(1000);
  depth(cv::Rect(25, 15, 4, 4)).setTo(1000);  // depth, not hand
  cv::Mat anchored = mask.clone();
  detail::anchor_no_depth_mask(anchored, depth, kCamera, cv::Rect(0, 0, 30, 20));
  EXPECT_EQ(cv::countNonZero(anchored(cv::Rect(2, 2, 10, 6))), 60) << "the hand stays whole";
  EXPECT_EQ(cv::countNonZero(anchored(cv::Rect(20, 2, 6, 6))), 0) << "lone skin without depth";
  EXPECT_EQ(cv::countNonZero(anchored(cv::Rect(2, 12, 10, 6))), 5)
      << "only the pixels with depth of a region below the anchor";
  // Farther away a pixel covers more: at 2 m the 5 px are 20 cm^2.
  depth(cv::Rect(2, 12, 5, 1)).setTo(2000);
  anchored = mask.clone();
  detail::anchor_no_depth_mask(anchored, depth, kCamera, cv::Rect(0, 0, 30, 20));
  EXPECT_EQ(cv::countNonZero(anchored(cv::Rect(2, 12, 10, 6))), 60);
  // Outside the area nothing changes.
  anchored = mask.clone();
  detail::anchor_no_depth_mask(anchored, depth, kCamera, cv::Rect(0, 0, 15, 20));
  EXPECT_EQ(cv::countNonZero(anchored(cv::Rect(20, 2, 6, 6))), 36);
}

TEST(NoDepthAnchor, ARegionWithLessSurfaceWithDepthThanAHandIsCleared) {
  cv::Mat mask(20, 30, CV_8U, cv::Scalar(0)), depth(20, 30, CV_16U, cv::Scalar(1000));
  mask(cv::Rect(2, 2, 4, 3)).setTo(255);   // 12 cm^2 with depth
  mask(cv::Rect(10, 2, 4, 4)).setTo(255);  // 16 cm^2
  mask(cv::Rect(20, 2, 6, 6)).setTo(255);  // 36 px, of which 12 cm^2 with depth
  depth(cv::Rect(20, 4, 6, 4)).setTo(0);
  mask(cv::Rect(2, 12, 10, 6)).setTo(255);  // 60 px, 10 with depth at 2 m: 40 cm^2
  depth(cv::Rect(2, 12, 10, 6)).setTo(0);
  depth(cv::Rect(2, 12, 10, 1)).setTo(2000);
  const AnchorCamera camera{100.0, 100.0, 0.0, 14.0};
  cv::Mat kept = mask.clone();
  detail::anchor_no_depth_mask(kept, depth, camera, cv::Rect(0, 0, 30, 20));
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(2, 2, 4, 3))), 0) << "12 cm^2 is no hand";
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(10, 2, 4, 4))), 16);
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(20, 2, 6, 6))), 0) << "only the pixels with depth count";
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(2, 12, 10, 6))), 60)
      << "far pixels cover more, and the region's pixels without depth stay with it";
  // A no-depth anchor above the least hand: the pixels without depth need it.
  kept = mask.clone();
  detail::anchor_no_depth_mask(kept, depth, {100.0, 100.0, 50.0, 14.0}, cv::Rect(0, 0, 30, 20));
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(2, 12, 10, 6))), 10);
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(10, 2, 4, 4))), 16);
}

TEST(NoDepthAnchor, AnchoredVotesThresholdToTheAnchoredMaskAtEveryThreshold) {
  const AnchorCamera cameras[] = {kCamera, {100.0, 100.0, 0.0, 5.0}, {100.0, 100.0, 6.0, 9.0}};
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const AnchorCamera& camera = cameras[seed % 3];
    Random r(seed);
    const cv::Size size(48 + static_cast<int>(r.below(20)), 36 + static_cast<int>(r.below(20)));
    // Smooth random votes (regions that merge as the threshold falls) and patches of depth.
    cv::Mat noise(size, CV_32F);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) noise.at<float>(y, x) = static_cast<float>(r.uniform());
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
    cv::normalize(noise, noise, -25, 60, cv::NORM_MINMAX);
    cv::Mat votes;
    noise.convertTo(votes, CV_8U);  // saturates below 0
    cv::Mat depth(size, CV_16U, cv::Scalar(0));
    for (int k = 0; k < 6; ++k) {
      const int w = 2 + static_cast<int>(r.below(8)), h = 2 + static_cast<int>(r.below(8));
      const cv::Rect patch(static_cast<int>(r.below(static_cast<std::uint64_t>(size.width - w))),
                           static_cast<int>(r.below(static_cast<std::uint64_t>(size.height - h))),
                           w, h);
      depth(patch).setTo(800 + static_cast<int>(r.below(800)));
    }
    const cv::Rect area = seed % 3 == 0 ? cv::Rect(3, 2, size.width - 9, size.height - 5)
                                        : cv::Rect(0, 0, size.width, size.height);
    cv::Mat anchored = votes.clone();
    detail::anchor_no_depth_votes(anchored, depth, camera, area);
    int lowered = 0, lowered_with_depth = 0;
    for (int t = 0; t < 60; ++t) {
      cv::Mat mask = votes > t;
      detail::anchor_no_depth_mask(mask, depth, camera, area);
      ASSERT_EQ(cv::countNonZero(mask != (anchored > t)), 0) << "seed " << seed << ", t " << t;
    }
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const int before = votes.at<std::uint8_t>(y, x), after = anchored.at<std::uint8_t>(y, x);
        ASSERT_LE(after, before);
        const bool with_depth = depth.at<std::uint16_t>(y, x) > 0;
        if ((with_depth && camera.min_region_cm2 == 0) || !area.contains(cv::Point(x, y))) {
          ASSERT_EQ(after, before) << "without a least region, pixels with depth keep their "
                                      "votes; outside the area every pixel does";
        }
        lowered += after < before;
        lowered_with_depth += with_depth && after < before;
      }
    EXPECT_GT(lowered, 0) << "seed " << seed << ": a test that can fail lowers some votes";
    if (camera.min_region_cm2 > 0) {
      EXPECT_GT(lowered_with_depth, 0) << "seed " << seed << ": small regions with depth too";
    }
  }
}

}  // namespace
}  // namespace handseg
