// The extractor concept (features/extractor_of.hpp): a plain class with an extractor's methods
// composes as a FeatureSet's template argument and, through make_extractor, as the run-time
// Extractor of a model, with the same features, planes and values both ways.

#include "handseg/features/extractor_of.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "handseg/features/feature_set.hpp"
#include "support/error_of.hpp"
#include "support/test_frames.hpp"

namespace handseg {
namespace {

// The mean of B, G and R at the pixel, and the same one pixel to the right. No base class.
class Brightness {
 public:
  std::string name() const { return "brightness"; }
  std::uint32_t version() const { return 1; }
  std::size_t plane_count() const { return 1; }
  std::size_t size() const { return 2; }
  ExtractorFeature feature(std::size_t k) const { return {0, static_cast<int>(k), 0}; }
  void prepare(const ExtractorPlanes& p) const {
    const cv::Rect a = p.area();
    for (int y = a.y; y < a.br().y; ++y) {
      const cv::Vec3b* bgr = p.frame().color.ptr<cv::Vec3b>(y);
      float* out = p.output(0).ptr<float>(y);
      for (int x = a.x; x < a.br().x; ++x) out[x] = (bgr[x][0] + bgr[x][1] + bgr[x][2]) / 765.f;
    }
  }
};

// 1 minus the red channel; it reads around the pixel (its reach) only to say so.
class Darkness {
 public:
  explicit Darkness(int reach = 0, std::string name = "darkness")
      : reach_(reach), name_(std::move(name)) {}
  std::string name() const { return name_; }
  std::uint32_t version() const { return 3; }
  std::string parameters() const { return "reach=" + std::to_string(reach_); }
  std::size_t plane_count() const { return 1; }
  std::size_t size() const { return 1; }
  std::string feature_name(std::size_t) const { return "darkness.red"; }
  int reach() const { return reach_; }
  void prepare(const ExtractorPlanes& p) const {
    const cv::Rect a = p.area();
    for (int y = a.y; y < a.br().y; ++y)
      for (int x = a.x; x < a.br().x; ++x)
        p.output(0).at<float>(y, x) = 1.f - p.frame().color.at<cv::Vec3b>(y, x)[2] / 255.f;
  }

 private:
  int reach_;
  std::string name_;
};

class Unnamed : public Brightness {
 public:
  std::string name() const { return "no spaces"; }
};

// The values of `indices` of `set` at every pixel of `frame`, feature after feature.
template <class Set>
std::vector<float> values_of(const Set& set, const Frame& frame,
                             const std::vector<std::uint16_t>& indices) {
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(indices), prepared, 1);
  std::vector<Pixel> pixels;
  for (int y = 0; y < frame.rows(); ++y)
    for (int x = 0; x < frame.cols(); ++x) pixels.emplace_back(x, y);
  std::vector<float> values(indices.size() * pixels.size());
  Set::extract(prepared, set.descriptors(indices), pixels, values.data(), pixels.size());
  return values;
}

TEST(ExtractorConcept, APlainClassIsAnExtractorWithTheInterfacesDefaults) {
  static_assert(is_extractor_v<Brightness> && is_extractor_v<Darkness>);
  static_assert(!is_extractor_v<int> && !is_extractor_v<ColorPatch<RgbSpace>>);
  static_assert(!is_extractor_v<CustomExtractors>);
  const auto brightness = make_extractor(Brightness{});
  EXPECT_EQ(brightness->name(), "brightness");
  EXPECT_EQ(brightness->parameters(), "");
  EXPECT_EQ(brightness->feature_name(1), "brightness.1");
  EXPECT_EQ(brightness->feature(1).dx, 1);
  EXPECT_FALSE(brightness->uses_depth());
  EXPECT_EQ(brightness->reach(), 0);
  EXPECT_TRUE(brightness->inputs().none());
  const auto darkness = make_extractor(Darkness(2));
  EXPECT_EQ(darkness->version(), 3u);
  EXPECT_EQ(darkness->parameters(), "reach=2");
  EXPECT_EQ(darkness->feature_name(0), "darkness.red");
  EXPECT_EQ(darkness->reach(), 2);
  EXPECT_EQ(darkness->feature(0).plane, 0u);
  // A class derived from Extractor is kept as it is, not wrapped.
  const auto wrapped = make_extractor(ExtractorOf<Brightness>(Brightness{}));
  EXPECT_NE(dynamic_cast<const ExtractorOf<Brightness>*>(wrapped.get()), nullptr);
}

TEST(ExtractorConcept, ComposesAsATemplateArgumentAsItDoesInAModel) {
  using Set = FeatureSet<ColorPatch<LabSpace>, Brightness, DepthDifference>;
  const Set set;
  ASSERT_EQ(set.size(), 27u + 2u + 100u);
  EXPECT_EQ(set.name(27), "brightness.0");
  EXPECT_EQ(set.group_name(28), "brightness");
  EXPECT_EQ(set.name(29), "depth.0");
  EXPECT_TRUE(set.uses_depth(29));
  EXPECT_FALSE(set.uses_depth(27));
  EXPECT_EQ(set.descriptor(27).plane, plane::count);
  EXPECT_EQ(set.descriptor(28).dx, 1);
  EXPECT_EQ(set.get<Brightness>().version(), 1u);

  const Frame frame = testing::random_frame(24, 32, 7);
  const std::vector<float> composed = values_of(set, frame, {27, 28});
  const auto n = static_cast<std::size_t>(frame.rows() * frame.cols());
  for (int y = 0; y < frame.rows(); ++y)
    for (int x = 0; x < frame.cols(); ++x) {
      const auto bgr = [&](int xx) {
        const cv::Vec3b c = frame.color.at<cv::Vec3b>(y, std::min(xx, frame.cols() - 1));
        return (c[0] + c[1] + c[2]) / 765.f;
      };
      ASSERT_FLOAT_EQ(composed[y * frame.cols() + x], bgr(x)) << x << "," << y;
      ASSERT_FLOAT_EQ(composed[n + y * frame.cols() + x], bgr(x + 1)) << x << "," << y;
    }
  // The same class as the run-time extractor of the thesis's layout: features 229 and 230.
  const HandFeatures hand =
      make_hand_features({}, DepthDifference(), {make_extractor(Brightness{})});
  EXPECT_EQ(hand.name(230), "brightness.1");
  EXPECT_EQ(values_of(hand, frame, {229, 230}), composed);
}

TEST(ExtractorConcept, MembersAndARunTimeListGetPlanesOfTheirOwn) {
  using Set = FeatureSet<Brightness, CustomExtractors, Darkness>;
  const Set set(Brightness{}, CustomExtractors({make_extractor(Darkness(1, "wide_darkness"))}),
                Darkness(0));
  ASSERT_EQ(set.size(), 4u);
  EXPECT_EQ(set.descriptor(0).plane, plane::count);
  EXPECT_EQ(set.descriptor(2).plane, plane::count + 1);
  EXPECT_EQ(set.descriptor(3).plane, plane::count + 2);
  EXPECT_EQ(set.get<Darkness>().parameters(), "reach=0");
  EXPECT_EQ(set.get<CustomExtractors>().extractors().at(0)->parameters(), "reach=1");

  const Frame frame = testing::random_frame(12, 10, 3);
  const std::vector<float> values = values_of(set, frame, {0, 2, 3});
  const auto n = static_cast<std::size_t>(frame.rows() * frame.cols());
  for (std::size_t p = 0; p < n; ++p) {
    const cv::Vec3b c =
        frame.color.at<cv::Vec3b>(static_cast<int>(p / 10), static_cast<int>(p % 10));
    ASSERT_FLOAT_EQ(values[p], (c[0] + c[1] + c[2]) / 765.f);
    ASSERT_FLOAT_EQ(values[n + p], 1.f - c[2] / 255.f);
    ASSERT_FLOAT_EQ(values[2 * n + p], values[n + p]);
  }
  // Each feature needs its own extractor's plane only.
  EXPECT_EQ(set.planes_needed({2}).count(), 1u);
  EXPECT_TRUE(set.planes_needed({2})[plane::count + 1]);
}

TEST(ExtractorConcept, AWrongDeclarationFailsWhenTheSetIsMade) {
  EXPECT_NE(testing::error_of([] {
              FeatureSet<ColorPatch<RgbSpace>, Unnamed> set;
            }).find("extractor 'no spaces': a name is 1 to 64 letters"),
            std::string::npos);
  // Names are unique across the members too, as a model file needs them.
  EXPECT_NE(testing::error_of([] {
              FeatureSet<Darkness, CustomExtractors> set(
                  Darkness(), CustomExtractors({make_extractor(Darkness(1))}));
            }).find("extractor 'darkness' is given twice"),
            std::string::npos);
}

}  // namespace
}  // namespace handseg
