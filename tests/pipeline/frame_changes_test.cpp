// Frame changes: each fixed perturbation does what its name says and nothing else; augmented
// copies are the same for a seed, change the truth with the frame only when mirrored, and train
// on twice the points with one copy per image.

#include <gtest/gtest.h>

#include "handseg/io/dataset.hpp"
#include "handseg/pipeline/frame_changes.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "handseg/synth/scene.hpp"
#include "support/error_of.hpp"
#include "support/generated_sessions.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

struct Generated {
  Frame frame;
  cv::Mat truth;
};

Generated generated_frame() {
  SceneParameters p;
  p.cols = 160;
  p.rows = 120;
  const SyntheticSession s = generate_session(p, 1, 5);
  return {s.frames[0].frame, s.frames[0].exact_mask};
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         cv::countNonZero(cv::Mat(a != b).reshape(1)) == 0;
}

// The copies of seeds 0..n-1 made with `options`, each of which must keep the color and the
// truth; `check(differs, depth, seed)` sees where a copy's depth differs and its depth. Returns
// how many copies changed the depth.
template <class Check>
int depth_changing_copies(const Generated& g, const AugmentationOptions& options, std::uint64_t n,
                          Check check) {
  int changed = 0;
  for (std::uint64_t seed = 0; seed < n; ++seed) {
    Frame f = g.frame;
    cv::Mat t = g.truth;
    augment(f, t, options, seed);
    EXPECT_TRUE(same(f.color, g.frame.color)) << "seed " << seed;
    EXPECT_TRUE(same(t, g.truth)) << "seed " << seed;
    const cv::Mat differs = f.depth != g.frame.depth;
    check(differs, f.depth, seed);
    if (cv::countNonZero(differs) > 0) ++changed;
  }
  return changed;
}

TEST(FrameChanges, NamesRoundTripAndUnknownOnesAreRefusedWithTheList) {
  for (const Perturbation p : all_perturbations())
    EXPECT_EQ(perturbation_named(perturbation_name(p)), p);
  EXPECT_EQ(perturbations_named("all").size(), all_perturbations().size());
  EXPECT_EQ(perturbations_named("dark,shift"),
            (std::vector<Perturbation>{Perturbation::Dark, Perturbation::Shift}));
  const std::string unknown = testing::error_of([] { perturbation_named("darker"); });
  EXPECT_NE(unknown.find("'darker' is unknown"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("depth-noise"), std::string::npos)
      << "the message lists the names: " << unknown;
  EXPECT_NE(testing::error_of([] { perturbations_named("dark,dark"); }).find("twice"),
            std::string::npos);
}

TEST(FrameChanges, DarkScalesTheColorAndLeavesTheDepth) {
  const Generated g = generated_frame();
  Frame f = g.frame;
  perturb(f, Perturbation::Dark);
  const cv::Vec3b before = g.frame.color.at<cv::Vec3b>(60, 80),
                  after = f.color.at<cv::Vec3b>(60, 80);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], 0.3 * before[c], 0.51);
  EXPECT_TRUE(same(f.depth, g.frame.depth));
  EXPECT_FALSE(same(f.color, g.frame.color)) << "a test that can fail";
}

// A dim room after the camera's gain: 60 % of the brightness on average, with noise that a
// flat color shows (about 24 levels at mid gray, less on dark pixels), the same for a seed.
TEST(FrameChanges, DimLowersTheBrightnessAndAddsNoiseThatGrowsWithTheSignal) {
  Frame f;
  f.color = cv::Mat(60, 80, CV_8UC3, cv::Scalar(128, 128, 128));
  f.color(cv::Rect(0, 0, 40, 60)).setTo(cv::Scalar(32, 32, 32));
  f.depth = cv::Mat(60, 80, CV_16U, cv::Scalar(900));
  Frame a = f, b = f, c = f;
  perturb(a, Perturbation::Dim, 3);
  perturb(b, Perturbation::Dim, 3);
  perturb(c, Perturbation::Dim, 4);
  EXPECT_TRUE(same(a.color, b.color));
  EXPECT_FALSE(same(a.color, c.color));
  EXPECT_TRUE(same(a.depth, f.depth));
  const cv::Rect dark(0, 0, 40, 60), gray(40, 0, 40, 60);
  cv::Scalar mean, deviation;
  cv::meanStdDev(a.color(gray), mean, deviation);
  EXPECT_NEAR(mean[1], 0.6 * 128, 4.0);
  EXPECT_GT(deviation[1], 15.0);
  EXPECT_LT(deviation[1], 35.0);
  cv::Scalar dark_mean, dark_deviation;
  cv::meanStdDev(a.color(dark), dark_mean, dark_deviation);
  EXPECT_NEAR(dark_mean[1], 0.6 * 32, 4.0);
  EXPECT_LT(dark_deviation[1], deviation[1]) << "shot noise grows with the signal";
}

TEST(FrameChanges, WarmAndCoolMoveRedAndBlueOppositeWays) {
  const Generated g = generated_frame();
  Frame warm = g.frame, cool = g.frame;
  perturb(warm, Perturbation::Warm);
  perturb(cool, Perturbation::Cool);
  const cv::Scalar base = cv::mean(g.frame.color), w = cv::mean(warm.color),
                   c = cv::mean(cool.color);
  EXPECT_LT(w[0], base[0]);  // blue
  EXPECT_GT(w[2], base[2]);  // red
  EXPECT_GT(c[0], base[0]);
  EXPECT_LT(c[2], base[2]);
}

TEST(FrameChanges, ShiftMovesTheDepthAgainstTheColor) {
  const Generated g = generated_frame();
  Frame f = g.frame;
  perturb(f, Perturbation::Shift);
  EXPECT_TRUE(same(f.color, g.frame.color));
  EXPECT_TRUE(same(f.depth(cv::Rect(4, 0, 156, 120)), g.frame.depth(cv::Rect(0, 0, 156, 120))));
  EXPECT_EQ(cv::countNonZero(f.depth(cv::Rect(0, 0, 4, 120))), 0)
      << "no depth comes in from the border";
}

TEST(FrameChanges, DepthNoiseKeepsInvalidPixelsInvalidAndIsTheSameForASeed) {
  const Generated g = generated_frame();
  Frame a = g.frame, b = g.frame, c = g.frame;
  perturb(a, Perturbation::DepthNoise, 3);
  perturb(b, Perturbation::DepthNoise, 3);
  perturb(c, Perturbation::DepthNoise, 4);
  EXPECT_TRUE(same(a.depth, b.depth));
  EXPECT_FALSE(same(a.depth, c.depth));
  EXPECT_FALSE(same(a.depth, g.frame.depth));
  const cv::Mat valid_before = g.frame.depth > kInvalidDepthMm,
                valid_after = a.depth > kInvalidDepthMm;
  EXPECT_TRUE(same(valid_before, valid_after));
}

TEST(FrameChanges, HolesRemoveDepthAtDepthEdgesOnly) {
  Frame f;
  f.color = cv::Mat(40, 40, CV_8UC3, cv::Scalar(90, 120, 200));
  f.depth = cv::Mat(40, 40, CV_16U, cv::Scalar(900));
  f.depth(cv::Rect(20, 0, 20, 40)).setTo(600);  // an edge at column 20
  perturb(f, Perturbation::Holes);
  EXPECT_EQ(f.depth.at<std::uint16_t>(10, 19), 0);
  EXPECT_EQ(f.depth.at<std::uint16_t>(10, 21), 0);
  EXPECT_EQ(f.depth.at<std::uint16_t>(10, 5), 900);
  EXPECT_EQ(f.depth.at<std::uint16_t>(10, 35), 600);
}

TEST(FrameChanges, RangeCutsTheDepthFarBehindTheNearestSurfaces) {
  Frame f;
  f.color = cv::Mat(40, 40, CV_8UC3, cv::Scalar(90, 120, 200));
  f.depth = cv::Mat(40, 40, CV_16U, cv::Scalar(1500));
  f.depth(cv::Rect(0, 0, 40, 10)).setTo(600);   // the nearest quarter: a hand in front
  f.depth(cv::Rect(0, 10, 40, 10)).setTo(850);  // within 0.3 m behind it
  perturb(f, Perturbation::Range);
  EXPECT_EQ(f.depth.at<std::uint16_t>(5, 5), 600);
  EXPECT_EQ(f.depth.at<std::uint16_t>(15, 5), 850);
  EXPECT_EQ(f.depth.at<std::uint16_t>(30, 5), 0) << "1.5 m, 0.9 m behind: cut";
}

TEST(FrameChanges, AnAugmentedCopyIsTheSameForASeedAndItsTruthFollowsTheMirror) {
  const Generated g = generated_frame();
  AugmentationOptions o;
  Frame a = g.frame, b = g.frame;
  cv::Mat ta = g.truth, tb = g.truth;
  augment(a, ta, o, 77);
  augment(b, tb, o, 77);
  EXPECT_TRUE(same(a.color, b.color));
  EXPECT_TRUE(same(a.depth, b.depth));
  EXPECT_TRUE(same(ta, tb));
  EXPECT_FALSE(same(a.color, g.frame.color)) << "a copy differs from the original";

  // The mirror alone: the truth is mirrored exactly when the frame is, so it stays on the hand.
  AugmentationOptions mirror_only;
  mirror_only.photometric = false;
  mirror_only.set_sensor(false);
  cv::Mat flipped;
  cv::flip(g.truth, flipped, 1);
  int mirrored = 0, kept = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    Frame f = g.frame;
    cv::Mat t = g.truth;
    augment(f, t, mirror_only, seed);
    if (same(f.color, g.frame.color)) {
      EXPECT_TRUE(same(t, g.truth));
      ++kept;
    } else {
      cv::Mat color;
      cv::flip(g.frame.color, color, 1);
      EXPECT_TRUE(same(f.color, color));
      EXPECT_TRUE(same(t, flipped));
      ++mirrored;
    }
  }
  EXPECT_GT(mirrored, 0);
  EXPECT_GT(kept, 0);
}

// The white balance alone: green, depth and truth stay; red and blue are each scaled by one
// factor over the whole image, drawn from the seed, the same factors photometric copies use.
TEST(FrameChanges, AWhiteBalanceCopyScalesRedAndBlueAlone) {
  const Generated g = generated_frame();
  AugmentationOptions wb;
  wb.photometric = wb.mirror = false;
  wb.set_sensor(false);
  wb.white_balance = true;
  int changed = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    Frame f = g.frame;
    cv::Mat t = g.truth;
    augment(f, t, wb, seed);
    EXPECT_TRUE(same(f.depth, g.frame.depth));
    EXPECT_TRUE(same(t, g.truth));
    std::vector<cv::Mat> before, after;
    cv::split(g.frame.color, before);
    cv::split(f.color, after);
    EXPECT_TRUE(same(after[1], before[1])) << "green stays";
    for (const int c : {0, 2}) {
      // One factor per channel: a brighter input is never made darker than a dimmer one.
      cv::Mat b, a;
      before[static_cast<std::size_t>(c)].convertTo(b, CV_64F);
      after[static_cast<std::size_t>(c)].convertTo(a, CV_64F);
      const cv::Mat unsaturated = (a < 250) & (b > 20);
      if (cv::countNonZero(unsaturated) == 0) continue;
      cv::Mat ratio = a / b;
      double lo = 0, hi = 0;
      cv::minMaxLoc(ratio, &lo, &hi, nullptr, nullptr, unsaturated);
      EXPECT_GE(lo, 0.74 - 0.03) << "seed " << seed << " channel " << c;
      EXPECT_LE(hi, 1.35 + 0.03) << "seed " << seed << " channel " << c;
      EXPECT_LE(hi - lo, 0.06) << "one factor for the whole channel";
    }
    if (!same(f.color, g.frame.color)) ++changed;
  }
  EXPECT_GT(changed, 0) << "a test that can fail: the copies change the color";
}

// The missing depth alone: color and truth stay, depth only loses values (edge holes, none near
// the camera, the range filter), never moves or changes them.
TEST(FrameChanges, ADepthGapsCopyOnlyRemovesDepth) {
  const Generated g = generated_frame();
  AugmentationOptions gaps;
  gaps.photometric = gaps.mirror = false;
  gaps.set_sensor(false);
  gaps.set_depth_gaps(true);
  const int changed = depth_changing_copies(
      g, gaps, 12, [](const cv::Mat& differs, const cv::Mat& depth, auto seed) {
        EXPECT_EQ(cv::countNonZero(differs & (depth != 0)), 0) << "seed " << seed;
      });
  EXPECT_GT(changed, 0) << "a test that can fail: the copies lose depth";
}

// Each of the sensor's depth changes can be drawn alone; it changes the depth only, and the
// minimum range removes only depth nearer than its farthest draw (0.8 m).
TEST(FrameChanges, EachDepthChangeAloneChangesOnlyTheDepth) {
  const Generated g = generated_frame();
  using Switch = bool AugmentationOptions::*;
  for (const Switch change :
       {&AugmentationOptions::misregistration, &AugmentationOptions::depth_noise,
        &AugmentationOptions::edge_holes, &AugmentationOptions::min_range,
        &AugmentationOptions::range_filter}) {
    AugmentationOptions one;
    one.photometric = one.mirror = false;
    one.set_sensor(false);
    one.*change = true;
    const int changed =
        depth_changing_copies(g, one, 16, [&](const cv::Mat& differs, const cv::Mat&, auto seed) {
          if (change == &AugmentationOptions::min_range) {
            const cv::Mat lost = differs & (g.frame.depth >= 800);
            EXPECT_EQ(cv::countNonZero(lost), 0) << "seed " << seed;
          }
        });
    EXPECT_GT(changed, 0) << augmentation_changes(one) << ": a change never drawn in 16 copies";
  }
}

// The changes a model's description names: a group where all of its changes are on.
TEST(FrameChanges, TheChangesAreNamedByGroupWhereAGroupIsWhole) {
  AugmentationOptions o;
  EXPECT_EQ(augmentation_changes(o), "photometric sensor mirror");
  o.misregistration = false;
  EXPECT_EQ(augmentation_changes(o), "photometric depth-noise depth-gaps mirror");
  o.depth_noise = o.range_filter = o.photometric = false;
  o.geometric = true;
  EXPECT_EQ(augmentation_changes(o), "edge-holes min-range mirror geometric");
  o.set_sensor(false);
  o.mirror = o.geometric = false;
  EXPECT_EQ(augmentation_changes(o), "none");
  o.white_balance = true;
  EXPECT_EQ(augmentation_changes(o), "white-balance");
  o.low_light = true;
  EXPECT_EQ(augmentation_changes(o), "white-balance low-light");
}

// Low-light copies: about one in two is dimmed (darker, noisy), the depth and the truth stay, and
// the other changes a seed draws are the same with them on or off.
TEST(FrameChanges, LowLightCopiesDimHalfOfTheCopiesAndLeaveTheOtherDraws) {
  const Generated g = generated_frame();
  AugmentationOptions depth_only;
  depth_only.photometric = depth_only.mirror = false;
  AugmentationOptions dimmed = depth_only;
  dimmed.low_light = true;
  int dim = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    Frame a = g.frame, b = g.frame;
    cv::Mat ta = g.truth, tb = g.truth;
    augment(a, ta, depth_only, seed);
    augment(b, tb, dimmed, seed);
    EXPECT_TRUE(same(a.depth, b.depth)) << "seed " << seed;
    EXPECT_TRUE(same(tb, g.truth));
    if (same(b.color, g.frame.color)) continue;
    ++dim;
    EXPECT_LT(cv::mean(b.color)[1], cv::mean(g.frame.color)[1] + 3.0) << "seed " << seed;
  }
  EXPECT_GE(dim, 4);
  EXPECT_LE(dim, 12);
}

// The geometric change: the truth moves with the color (the hand's pixels keep the hand's
// colors), the focal length scales with the image, and what comes in from outside the image
// has no depth and no truth.
TEST(FrameChanges, AZoomedAndTurnedCopyKeepsItsTruthOnTheHandAndScalesTheFocalLength) {
  const Generated g = generated_frame();
  AugmentationOptions geometric_only;
  geometric_only.photometric = geometric_only.mirror = false;
  geometric_only.set_sensor(false);
  geometric_only.geometric = true;
  const cv::Scalar hand_color = cv::mean(g.frame.color, g.truth == mask_value::skin);
  int zoomed_in = 0, zoomed_out = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    Frame f = g.frame;
    cv::Mat t = g.truth;
    augment(f, t, geometric_only, seed);
    ASSERT_EQ(f.color.size(), g.frame.color.size());
    ASSERT_EQ(t.size(), g.truth.size());
    const double scale = f.intrinsics.fx / g.frame.intrinsics.fx;
    EXPECT_NEAR(f.intrinsics.fy / g.frame.intrinsics.fy, scale, 1e-9);
    ASSERT_TRUE(scale >= 0.6 - 1e-9 && scale <= 1.6 + 1e-9) << scale;
    (scale > 1 ? zoomed_in : zoomed_out) += 1;
    // The hand's area scales with the square of the scale, less what the turn takes out of
    // the image.
    const double area = cv::countNonZero(t == mask_value::skin);
    const double before = cv::countNonZero(g.truth == mask_value::skin);
    EXPECT_LE(area / before, 1.1 * scale * scale) << "seed " << seed;
    EXPECT_GT(area, 0) << "seed " << seed;
    // The truth's hand pixels are the hand's colors, not the background's.
    const cv::Scalar moved = cv::mean(f.color, t == mask_value::skin);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(moved[c], hand_color[c], 12.0) << "seed " << seed;
    // Pixels without truth from outside the image have no depth.
    if (scale < 0.95) {
      EXPECT_EQ(t.at<std::uint8_t>(0, 0), mask_value::invalid);
      EXPECT_EQ(f.depth.at<std::uint16_t>(0, 0), 0);
    }
  }
  EXPECT_GT(zoomed_in, 0);
  EXPECT_GT(zoomed_out, 0);
}

TEST(FrameChanges, TrainingWithOneCopyPerImageTrainsOnTwiceThePoints) {
  testing::TemporaryFolder folder("augment");
  testing::write_generated_sessions(folder.path(), 2, 2, 300, 128, 96);
  const std::vector<Session> sessions = open_dataset(folder.path());
  ModelTrainingOptions o;
  o.forest.trees = 4;
  o.forest.max_depth = 8;
  o.points.skin = o.points.non_skin = 100;
  o.choose_threshold = false;
  ModelTrainingReport plain, augmented;
  const Model a = train_model(sessions, o, {}, {}, &plain);
  o.augment.copies = 1;
  const Model b = train_model(sessions, o, {}, {}, &augmented);
  EXPECT_EQ(augmented.images, 2 * plain.images);
  EXPECT_GT(augmented.points, plain.points * 3 / 2);
  EXPECT_NE(b.training.description.find("1 augmented copies"), std::string::npos)
      << b.training.description;
  EXPECT_NE(a.forest.node_count(), b.forest.node_count()) << "the copies changed what was learnt";
}

}  // namespace
}  // namespace handseg
