#include "spatialpin/reason/answer_parse.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace spatialpin {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;

double Length(std::string_view reply, std::string_view default_unit = "") {
  auto q = ParseQuantity(reply, Dimension::kLength, default_unit);
  return q ? q->value_si : -1;
}

TEST(ParseQuantity, UnitsToMetres) {
  EXPECT_NEAR(Length("The mug is 12 cm tall."), 0.12, 1e-12);
  EXPECT_NEAR(Length("about 0.45m"), 0.45, 1e-12);
  EXPECT_NEAR(Length("roughly 450 millimetres"), 0.45, 1e-12);
  EXPECT_NEAR(Length("It is 3 inches wide"), 0.0762, 1e-12);
  EXPECT_NEAR(Length("**Answer:** 2 feet"), 0.6096, 1e-12);
  EXPECT_NEAR(Length("1,200 mm"), 1.2, 1e-12);
  EXPECT_NEAR(Length("1.5 meters"), 1.5, 1e-12);
  EXPECT_NEAR(Length(".5 m"), 0.5, 1e-12);
}

TEST(ParseQuantity, NumberWords) {
  EXPECT_NEAR(Length("about half a meter"), 0.5, 1e-12);
  EXPECT_NEAR(Length("one and a half meters"), 1.5, 1e-12);
  EXPECT_NEAR(Length("twenty-five centimeters"), 0.25, 1e-12);
  EXPECT_NEAR(Length("a foot away"), 0.3048, 1e-12);
  EXPECT_NEAR(Length("two hundred and five millimeters"), 0.205, 1e-12);
  EXPECT_NEAR(Length("one point five metres"), 1.5, 1e-12);
  EXPECT_NEAR(Length("three quarters of a meter"), 0.75, 1e-12);
}

TEST(ParseQuantity, FeetAndInchesAndRanges) {
  EXPECT_NEAR(Length("5'3\""), (5 + 3.0 / 12) * 0.3048, 1e-12);
  EXPECT_NEAR(Length("5 feet 6 inches"), 5.5 * 0.3048, 1e-12);
  EXPECT_NEAR(Length("20-30 cm"), 0.25, 1e-12);
  EXPECT_NEAR(Length("between 1 and 2 m"), 1.5, 1e-12);
  EXPECT_NEAR(Length("10 to 20 centimeters"), 0.15, 1e-12);
  EXPECT_NEAR(Length("50 cm to 1 m"), 0.75, 1e-12);
}

TEST(ParseQuantity, IndicesAreNotMeasurements) {
  EXPECT_NEAR(Length("Object 1 is 30 cm from object 2."), 0.30, 1e-12);
  EXPECT_NEAR(Length("The distance between object 1 and object 2 is 30.", "cm"), 0.30, 1e-12);
  EXPECT_NEAR(Length("Region [0] is 4 in tall"), 0.1016, 1e-12);
  // "in" followed by a word is the preposition, so no unit: no number.
  EXPECT_LT(Length("5 in the box"), 0);
}

TEST(ParseQuantity, NoNumber) {
  EXPECT_FALSE(ParseQuantity("I cannot tell from the image.", Dimension::kLength));
  EXPECT_FALSE(ParseQuantity("It is 30.", Dimension::kLength));  // no unit, no default
  EXPECT_FALSE(ParseQuantity("It is 30 degrees.", Dimension::kLength));  // wrong dimension
  EXPECT_FALSE(ParseQuantity("", Dimension::kLength));
}

TEST(ParseQuantity, Angles) {
  auto deg = [](std::string_view r) {
    auto q = ParseQuantity(r, Dimension::kAngle);
    return q ? q->value_si * 180 / std::numbers::pi : -1;
  };
  EXPECT_NEAR(deg("tilted by 30\xC2\xB0"), 30, 1e-9);
  EXPECT_NEAR(deg("about 45 degrees"), 45, 1e-9);
  EXPECT_NEAR(deg("0.5 rad"), 0.5 * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(deg("ninety degrees"), 90, 1e-9);
  EXPECT_NEAR(deg("The angle between object 0 and object 3 is 12 deg"), 12, 1e-9);
}

TEST(UnitToSi, KnownAndUnknown) {
  EXPECT_DOUBLE_EQ(*UnitToSi("CM", Dimension::kLength), 0.01);
  EXPECT_FALSE(UnitToSi("cm", Dimension::kAngle));
  EXPECT_FALSE(UnitToSi("parsec", Dimension::kLength));
}

TEST(ParseYesNo, LeadingWordAndNegations) {
  EXPECT_EQ(ParseYesNo("Yes."), true);
  EXPECT_EQ(ParseYesNo("**No**, the mug is behind the box."), false);
  EXPECT_EQ(ParseYesNo("The mug is not to the left of the box."), false);
  EXPECT_EQ(ParseYesNo("It isn't tilted."), false);
  EXPECT_EQ(ParseYesNo("That is correct: it is taller."), true);
  EXPECT_EQ(ParseYesNo("Yes, although it is not by much."), true);
  EXPECT_EQ(ParseYesNo("The mug is to the left of the box."), std::nullopt);
  EXPECT_EQ(ParseYesNo(""), std::nullopt);
}

TEST(ParseObjectChoice, ByIndexAndByName) {
  const std::vector<ObjectName> objects = {{0, "red mug"}, {1, "blue box"}, {2, "green box"}};
  EXPECT_EQ(ParseObjectChoice("Object 2", objects), 2);
  EXPECT_EQ(ParseObjectChoice("obj #1 is bigger", objects), 1);
  EXPECT_EQ(ParseObjectChoice("Region [0]", objects), 0);
  EXPECT_EQ(ParseObjectChoice("The red mug is more to the left than the blue box.", objects), 0);
  EXPECT_EQ(ParseObjectChoice("The blue box.", objects), 1);
  // "mug" is unique as a noun; "box" is not, so "the box" names nobody.
  EXPECT_EQ(ParseObjectChoice("the mug", objects), 0);
  EXPECT_EQ(ParseObjectChoice("the box", objects), std::nullopt);
  EXPECT_EQ(ParseObjectChoice("Neither of them", objects), std::nullopt);
  EXPECT_EQ(ParseObjectChoice("object 7", objects), std::nullopt);
}

TEST(ParseObjectList, OrderOfMentionAndNone) {
  const std::vector<ObjectName> objects = {{0, "red mug"}, {1, "blue box"}, {4, "cone"}};
  EXPECT_EQ(ParseObjectList("The cone and the red mug are not upright.", objects), (std::vector<int>{4, 0}));
  EXPECT_TRUE(ParseObjectList("None of them.", objects).empty());
}

TEST(ParseCount, DigitsAndWords) {
  EXPECT_EQ(ParseCount("There are 3 objects."), 3);
  EXPECT_EQ(ParseCount("three"), 3);
  EXPECT_EQ(ParseCount("None."), 0);
  EXPECT_EQ(ParseCount("Object 2 and object 3 are tilted: two in total"), 2);
  EXPECT_EQ(ParseCount("I am not sure"), std::nullopt);
}

TEST(FindQuantities, EachQuotedQuantityOrRangeMidpoints) {
  const auto values = [](std::string_view text, QuantityRanges ranges, Dimension d = Dimension::kLength) {
    std::vector<double> v;
    for (const auto& q : FindQuantities(text, d, ranges)) v.push_back(q.value_si);
    return v;
  };
  const std::string_view text = "Depth ranges from 57.50 cm to 1.15 m; the mug is half a meter away, 12 in the corner";
  EXPECT_THAT(values(text, QuantityRanges::kEach),
              ElementsAre(DoubleNear(0.575, 1e-12), DoubleNear(1.15, 1e-12), DoubleNear(0.5, 1e-12)));
  EXPECT_THAT(values(text, QuantityRanges::kMidpoint), ElementsAre(DoubleNear(0.8625, 1e-12), DoubleNear(0.5, 1e-12)));
  EXPECT_THAT(values("20-30 cm", QuantityRanges::kEach), ElementsAre(DoubleNear(0.2, 1e-12), DoubleNear(0.3, 1e-12)));
  EXPECT_THAT(values("20-30 cm", QuantityRanges::kMidpoint), ElementsAre(DoubleNear(0.25, 1e-12)));
  // A sign only where no word or number ends just before the '-'.
  EXPECT_THAT(values("from -12.5 cm to x, x-5 cm", QuantityRanges::kEach),
              ElementsAre(DoubleNear(-0.125, 1e-12), DoubleNear(0.05, 1e-12)));
  EXPECT_THAT(values("tilted 30 degrees, 20 cm away", QuantityRanges::kEach, Dimension::kAngle),
              ElementsAre(DoubleNear(std::numbers::pi / 6, 1e-12)));
  EXPECT_TRUE(values("3 objects, 5 minutes, 7 mice", QuantityRanges::kEach).empty());
}

TEST(ParseDirection, Synonyms) {
  EXPECT_EQ(ParseDirection("It moved to the left."), "left");
  EXPECT_EQ(ParseDirection("in front of the box"), "front");
  EXPECT_EQ(ParseDirection("It is underneath"), "below");
  EXPECT_EQ(ParseDirection("unknown"), std::nullopt);
}

}  // namespace
}  // namespace spatialpin
