// FeatureChoice: groups, ranges and names resolve to a layout's indices in the order chosen; the
// text form parses back to the same choice; bad text and bad choices are refused by name.

#include "handseg/features/feature_choice.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/features/feature_set.hpp"

namespace handseg {
namespace {

TEST(FeatureChoice, GroupsResolveToTheirFamilies) {
  const HandFeatures features = make_hand_features();
  EXPECT_EQ(FeatureChoice::all().resolve(features), features.all());
  EXPECT_EQ(FeatureChoice::color().resolve(features), features.color_only());
  EXPECT_EQ(FeatureChoice::depth().resolve(features), features.depth_only());
  EXPECT_EQ(FeatureChoice::parse("both").resolve(features).size(), 229u);
  EXPECT_EQ(FeatureChoice::parse("all").resolve(features).size(), 229u);
  EXPECT_EQ(FeatureChoice::parse("depth").resolve(features).front(), 129);
}

TEST(FeatureChoice, ListsMixRangesNamesAndGroupsInTheOrderGiven) {
  const HandFeatures features = make_hand_features();
  const FeatureChoice list = FeatureChoice::parse("0-2,81,lab[-1,0].a,depth.3");
  EXPECT_EQ(list.resolve(features), (std::vector<std::uint16_t>{0, 1, 2, 81, 54 + 4, 132}));
  EXPECT_EQ(FeatureChoice::range(0, 2)
                .then(FeatureChoice::indices({81}))
                .then(FeatureChoice::named("lab[-1,0].a"))
                .then(FeatureChoice::named("depth.3"))
                .resolve(features),
            list.resolve(features));
  const auto mixed = FeatureChoice::parse("depth,5").resolve(features);
  ASSERT_EQ(mixed.size(), 101u);
  EXPECT_EQ(mixed.back(), 5);
}

TEST(FeatureChoice, TheTextParsesBackToTheSameChoice) {
  for (const std::string text : {"both", "color", "depth", "0-2,81,lab[-1,0].a,depth.3", "7"}) {
    const FeatureChoice choice = FeatureChoice::parse(text);
    EXPECT_EQ(choice.text(), text);
    EXPECT_EQ(FeatureChoice::parse(choice.text()), choice);
  }
  EXPECT_EQ(FeatureChoice::parse("all").text(), "both");
  EXPECT_EQ(FeatureChoice::indices({3, 4, 9}).text(), "3,4,9");
}

void expect_refused(const std::string& text, const std::string& says) {
  const HandFeatures features = make_hand_features();
  try {
    FeatureChoice::parse(text).resolve(features);
    ADD_FAILURE() << "'" << text << "' was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(FeatureChoice, BadChoicesAreRefusedWithWhatIsWrong) {
  expect_refused("5-2", "'5-2' runs backwards");
  expect_refused("0,,1", "has an empty item");
  expect_refused("", "has an empty item");
  expect_refused("3-", "'3-' is not an index or a range");
  expect_refused("99999999999999999999", "is not an index or a range");
  expect_refused("300", "feature index 300 is out of range (229 features)");
  expect_refused("lab[9,9].a", "no feature is named 'lab[9,9].a'");
  expect_refused("color,0", "chooses feature 0 (rgb[-1,-1].r) twice");
  EXPECT_THROW(FeatureChoice::range(4, 3), Error);
  EXPECT_THROW(FeatureChoice::named(""), Error);
}

}  // namespace
}  // namespace handseg
