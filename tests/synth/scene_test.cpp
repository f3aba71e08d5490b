#include "handseg/synth/scene.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "handseg/io/dataset.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

SceneParameters small(SceneFamily family = SceneFamily::Mixed) {
  SceneParameters p;
  p.cols = 160;
  p.rows = 120;
  p.family = family;
  return p;
}

}  // namespace

TEST(GeneratedScenes, DeterministicFromTheSeed) {
  const auto a = generate_session(small(), 2, 5), b = generate_session(small(), 2, 5),
             c = generate_session(small(), 2, 6);
  EXPECT_EQ(cv::norm(a.frames[1].frame.color, b.frames[1].frame.color, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(a.frames[1].frame.depth, b.frames[1].frame.depth, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a.frames[1].frame.color, c.frames[1].frame.color, cv::NORM_L1), 0.0);
}

// The installed models are trained on generated sessions, so a seed must give the same scene
// on every compiler and build (CI builds with gcc and with clang): C++ leaves the order of a
// call's argument evaluation to the compiler, and a random draw inside an argument list would
// make the scenes differ. The digests are those of the current generator; a deliberate change
// of the scenes changes them (and is a CHANGELOG entry).
TEST(GeneratedScenes, TheSameOnEveryCompiler) {
  auto digest = [](const SyntheticSession& s) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the images' bytes
    auto add = [&](const cv::Mat& m) {
      const cv::Mat c = m.isContinuous() ? m : m.clone();
      const auto* p = c.ptr<std::uint8_t>();
      for (std::size_t i = 0; i < c.total() * c.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
    };
    add(s.reference.color);
    add(s.reference.depth);
    for (const auto& f : s.frames) {
      add(f.frame.color);
      add(f.frame.depth);
      add(f.exact_mask);
    }
    return h;
  };
  const std::pair<SceneFamily, std::uint64_t> expected[] = {
      {SceneFamily::Mixed, 3448492582855856796ull},
      {SceneFamily::ColorFavoured, 17631733290108093691ull},
      {SceneFamily::DepthFavoured, 15919365987945714923ull},
      {SceneFamily::Person, 14480381334681989570ull},
      {SceneFamily::Desk, 3590975362298944891ull}};
  for (const auto& [family, value] : expected)
    EXPECT_EQ(digest(generate_session(small(family), 2, 7)) ^
                  digest(generate_session(small(family), 1, 8)),
              value)
        << to_string(family);
}

TEST(GeneratedScenes, ExactMasksAndAStructuredLightDepth) {
  const auto s = generate_session(small(), 5, 11);
  ASSERT_EQ(s.frames.size(), 5u);
  for (const auto& f : s.frames) {
    validate_mask(f.exact_mask, f.frame.color.size(), "generated");
    EXPECT_GT(cv::countNonZero(f.exact_mask == 128), 100) << to_string(f.pose);
    // Invalid depth exists (shadows, dark surfaces, edges) and is marked invalid in the mask.
    const cv::Mat invalid = f.frame.depth <= kInvalidDepthMm;
    EXPECT_GT(cv::countNonZero(invalid), 0);
    EXPECT_EQ(cv::countNonZero(invalid & (f.exact_mask != 0)), 0);
  }
  // The reference has no hand: where the frame's hand is, the reference is farther.
  const auto& f = s.frames[0];
  int behind = 0, hand = 0;
  for (int y = 0; y < f.exact_mask.rows; ++y)
    for (int x = 0; x < f.exact_mask.cols; ++x)
      if (f.exact_mask.at<std::uint8_t>(y, x) == 128 &&
          s.reference.depth.at<std::uint16_t>(y, x) > 10) {
        ++hand;
        behind +=
            s.reference.depth.at<std::uint16_t>(y, x) > f.frame.depth.at<std::uint16_t>(y, x) + 10;
      }
  EXPECT_GT(behind, hand * 9 / 10);
  // Quantisation grows with distance: distinct depth values are farther apart far away.
  std::vector<int> near_values, far_values;
  for (int y = 0; y < f.frame.depth.rows; ++y)
    for (int x = 0; x < f.frame.depth.cols; ++x) {
      const int d = f.frame.depth.at<std::uint16_t>(y, x);
      if (d > 10 && d < 700) near_values.push_back(d);
      if (d > 1100) far_values.push_back(d);
    }
  auto mean_gap = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v.size() > 1 ? double(v.back() - v.front()) / double(v.size() - 1) : 0.0;
  };
  ASSERT_FALSE(near_values.empty() || far_values.empty());
  EXPECT_GT(mean_gap(far_values), mean_gap(near_values));
}

// Color alone must be fooled: the depth-favoured family has non-hand pixels of skin color.
TEST(GeneratedScenes, SkinColoredDistractorsInTheDepthFavouredFamily) {
  const auto s = generate_session(small(SceneFamily::DepthFavoured), 1, 3);
  const auto& f = s.frames[0];
  const cv::Scalar hand = cv::mean(f.frame.color, f.exact_mask == 128);
  int alike = 0;
  for (int y = 0; y < f.exact_mask.rows; ++y)
    for (int x = 0; x < f.exact_mask.cols; ++x) {
      if (f.exact_mask.at<std::uint8_t>(y, x) != 255) continue;
      const cv::Vec3b c = f.frame.color.at<cv::Vec3b>(y, x);
      alike += std::abs(c[0] - hand[0]) + std::abs(c[1] - hand[1]) + std::abs(c[2] - hand[2]) < 45;
    }
  EXPECT_GT(alike, 50);
}

// The desk family: a person typing, the right hand on the mouse in the second frame, so both
// hands are apart in it, in many sessions (the camera's framing leaves one out now and then);
// nothing nearer than the camera's minimum range (0.35 m or more) keeps its depth.
TEST(GeneratedScenes, DeskScenesShowBothHandsAndLoseDepthNearTheCamera) {
  EXPECT_STREQ(to_string(scene_family_from_string("desk")), "desk");
  SceneParameters p = small(SceneFamily::Desk);
  p.cols = 320;
  p.rows = 240;
  int with_hand = 0, both = 0;
  const int sessions = 8;
  for (int seed = 1; seed <= sessions; ++seed) {
    const auto s = generate_session(p, 2, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(s.frames[0].pose, HandPose::Touching);
    const auto& f = s.frames[1];
    EXPECT_EQ(f.pose, HandPose::Grasping);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(f.exact_mask == 128, labels, stats, centroids);
    int hands = 0;
    for (int i = 1; i < n; ++i) hands += stats.at<int>(i, cv::CC_STAT_AREA) >= 40;
    with_hand += hands > 0;
    both += hands >= 2;
    double nearest = 0;
    cv::minMaxLoc(f.frame.depth, &nearest, nullptr, nullptr, nullptr,
                  f.frame.depth > kInvalidDepthMm);
    EXPECT_GE(nearest, 350.0) << "seed " << seed;
  }
  EXPECT_GE(with_hand, sessions * 3 / 4) << "frames with a hand in view";
  EXPECT_GE(both, sessions * 3 / 8) << "frames with both hands apart, of " << with_hand;
}

TEST(GeneratedScenes, WrittenAsADataSetSession) {
  testing::TemporaryFolder dir("scene");
  SceneParameters p = small();
  p.captures = 3;
  const auto s = generate_session(p, 2, 1);
  write_session(s, dir.path() / "s0");
  const Session session = open_session(dir.path() / "s0");
  ASSERT_EQ(session.frames.size(), 2u);
  EXPECT_EQ(cv::norm(session.read_mask("000001"), s.frames[1].exact_mask, cv::NORM_L1), 0.0);
  EXPECT_NEAR(session.intrinsics.fx, 525.0 * 160 / 640, 1e-9);
  // Averaging three captures leaves fewer invalid pixels than one.
  const int one = cv::countNonZero(session.read_reference(false).depth <= 10);
  const int averaged = cv::countNonZero(session.read_reference(true).depth <= 10);
  EXPECT_LT(averaged, one);
}

TEST(GeneratedScenes, RejectsBadParameters) {
  SceneParameters p = small();
  p.rows = 4;
  EXPECT_THROW(generate_session(p, 1, 1), Error);
  EXPECT_THROW(scene_family_from_string("ec3"), Error);
}

}  // namespace handseg
