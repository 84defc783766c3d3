#include "spatialpin/reason/reply_parsers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using spatialpin::testing::ErrorOf;

void ExpectObject(const VlmObject& o, int index, const std::string& name, const std::string& color,
                  const std::string& texture, const std::string& location) {
  EXPECT_EQ(o.index, index);
  EXPECT_EQ(o.name, name);
  EXPECT_EQ(o.color, color);
  EXPECT_EQ(o.texture, texture);
  EXPECT_EQ(o.location, location);
}

// ---- objects ---------------------------------------------------------------

TEST(ParseObjectsReply, TheAskedForFormat) {
  const auto objs = ParseObjectsReply(
      "Object 0: name=coffee mug; color=red; texture=glossy ceramic; location=lower left, next to the laptop\n"
      "Object 1: name=laptop; color=silver and black; texture=brushed aluminium; location=centre\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "coffee mug", "red", "glossy ceramic", "lower left, next to the laptop");
  ExpectObject(objs[1], 1, "laptop", "silver and black", "brushed aluminium", "centre");
}

TEST(ParseObjectsReply, MarkdownBulletsBoldObjAndProseAround) {
  const auto objs = ParseObjectsReply(
      "Sure! Here are the objects I can see in the image:\n\n"
      "- **Obj 0**: Name: banana; Colour: bright yellow; Texture: smooth peel; Location: top right\n"
      "* **Obj. 1** - name: bowl, color: white, material: matte porcelain, position: middle of the table\n\n"
      "Let me know if you need anything else.");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "banana", "bright yellow", "smooth peel", "top right");
  ExpectObject(objs[1], 1, "bowl", "white", "matte porcelain", "middle of the table");
}

TEST(ParseObjectsReply, HeadingBlocksWithFieldsOnTheirOwnLines) {
  const auto objs = ParseObjectsReply(
      "### Object 1: Stapler\n"
      "- **Color:** black and grey\n"
      "- **Texture:** plastic\n"
      "- **Location:** bottom centre\n\n"
      "### Object 2 (pen)\n"
      "- Colour: blue\n"
      "- Location: right of the stapler\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 1, "Stapler", "black and grey", "plastic", "bottom centre");
  ExpectObject(objs[1], 2, "pen", "blue", "", "right of the stapler");
}

TEST(ParseObjectsReply, ThePapersSentenceFormat) {
  const auto objs = ParseObjectsReply(
      "Object 0: mug of color dark green, texture glazed ceramic at location left side of the desk.\n"
      "Object 1: book of color navy blue, texture matte paper at the top right corner\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "mug", "dark green", "glazed ceramic", "left side of the desk");
  ExpectObject(objs[1], 1, "book", "navy blue", "matte paper", "top right corner");
}

TEST(ParseObjectsReply, NumberedListsGiveTheIndex) {
  const auto objs = ParseObjectsReply(
      "1. name=cup; color=orange; texture=paper; location=front\n"
      "2) Object 5: name=lid; color=white; texture=plastic; location=on the cup\n"
      "3. Remote control\n");
  ASSERT_EQ(objs.size(), 3u);
  ExpectObject(objs[0], 1, "cup", "orange", "paper", "front");
  ExpectObject(objs[1], 5, "lid", "white", "plastic", "on the cup");
  ExpectObject(objs[2], 3, "Remote control", "", "", "");
}

TEST(ParseObjectsReply, FreeTextKeepsTheModelsWords) {
  const auto objs = ParseObjectsReply(
      "1. **Object 0:** Red ceramic mug; glossy texture; located at the bottom left.\n"
      "2. **Object 1:** Laptop - silver, open, in the centre\n"
      "3. Object 2: stapler\n");
  ASSERT_EQ(objs.size(), 3u);
  ExpectObject(objs[0], 0, "Red ceramic mug", "", "", "");
  EXPECT_EQ(objs[0].description, "Red ceramic mug; glossy texture; located at the bottom left");
  ExpectObject(objs[1], 1, "Laptop", "", "", "");
  EXPECT_EQ(objs[1].description, "Laptop - silver, open, in the centre");
  EXPECT_EQ(objs[2].name, "stapler");
  EXPECT_EQ(objs[2].description, "");
}

TEST(ParseObjectsReply, JsonInACodeFence) {
  const auto objs = ParseObjectsReply(
      "Here is the list:\n```json\n"
      R"([{"index": 0, "name": "apple", "color": "red", "texture": "shiny", "location": "left"},)"
      "\n"
      R"( {"index": "Object 1", "name": "pear", "colour": "green", "material": "matte", "position": "right"}])"
      "\n```\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "apple", "red", "shiny", "left");
  ExpectObject(objs[1], 1, "pear", "green", "matte", "right");
}

TEST(ParseObjectsReply, JsonUnderAnObjectsKey) {
  const auto objs = ParseObjectsReply(R"({"objects": [{"name": "can", "color": "silver"}, {"name": "box"}]})");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "can", "silver", "", "");
  ExpectObject(objs[1], 1, "box", "", "", "");
}

TEST(ParseObjectsReply, MarkdownTable) {
  const auto objs = ParseObjectsReply(
      "| Object | Name | Color | Texture | Location |\n"
      "|:------:|------|-------|---------|----------|\n"
      "| Object 0 | **scissors** | orange handles | metal and plastic | bottom left |\n"
      "| 1 | tape | clear | glossy | top |\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "scissors", "orange handles", "metal and plastic", "bottom left");
  ExpectObject(objs[1], 1, "tape", "clear", "glossy", "top");
}

TEST(ParseObjectsReply, UnnumberedFieldListsAreNumberedInOrder) {
  const auto objs = ParseObjectsReply(
      "Name: kettle, Color: white, Texture: plastic, Location: left\n"
      "Name: toaster, Color: chrome, Texture: metal, Location: right\n");
  ASSERT_EQ(objs.size(), 2u);
  ExpectObject(objs[0], 0, "kettle", "white", "plastic", "left");
  ExpectObject(objs[1], 1, "toaster", "chrome", "metal", "right");
}

TEST(ParseObjectsReply, ProseMentioningAnObjectIsNotAHeader) {
  const auto objs = ParseObjectsReply(
      "Object 0: name=mug; color=red; texture=ceramic; location=left\n"
      "Object 0 is partly hidden behind the laptop, by name: nothing else.\n");
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_EQ(objs[0].name, "mug");
}

TEST(ParseObjectsReply, NoObjectIsAnErrorWithTheStageAndTheReply) {
  const std::string e = ErrorOf([] { ParseObjectsReply("I see a cluttered desk with many things on it."); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'objects'"));
  EXPECT_THAT(e, HasSubstr("no object found"));
  EXPECT_THAT(e, HasSubstr("I see a cluttered desk"));
}

TEST(ParseObjectsReply, RepeatedIndexIsAnError) {
  const std::string e = ErrorOf([] { ParseObjectsReply("Object 1: name=a; color=b\nObject 1: name=c; color=d"); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'objects'"));
  EXPECT_THAT(e, HasSubstr("object index 1 appears twice"));
}

TEST(ParseObjectsReply, NamelessObjectIsAnError) {
  const std::string e = ErrorOf([] { ParseObjectsReply("Object 0:\n- Color: red\n- Texture: wood"); });
  EXPECT_THAT(e, HasSubstr("object 0 has no name"));
}

TEST(ParseObjectsReply, LongRepliesAreTruncatedInTheError) {
  const std::string reply = "nothing here " + std::string(5000, 'x');
  const std::string e = ErrorOf([&] { ParseObjectsReply(reply); });
  EXPECT_THAT(e, HasSubstr("nothing here"));
  EXPECT_THAT(e, HasSubstr("more bytes"));
  EXPECT_LT(e.size(), 1000u);
}

// ---- canonicalization -------------------------------------------------------

TEST(ParseCanonicalizeReply, TheAskedForFormat) {
  const CanonicalizeReply r = ParseCanonicalizeReply(
      "Visual cues: The objects are seen from the side, the camera slightly elevated.\n"
      "Spatial data: Depth ranges from 57.50 cm to 115.00 cm, a large spread.\n"
      "Conclusion: horizontal.");
  EXPECT_EQ(r.angle, ShotAngle::kHorizontal);
  EXPECT_EQ(r.visual_reasoning, "The objects are seen from the side, the camera slightly elevated.");
  EXPECT_EQ(r.spatial_reasoning, "Depth ranges from 57.50 cm to 115.00 cm, a large spread.");
  EXPECT_EQ(r.conclusion, "horizontal.");
  EXPECT_THAT(r.quoted_lengths_m, ElementsAre(DoubleNear(0.575, 1e-12), DoubleNear(1.15, 1e-12)));
}

TEST(ParseCanonicalizeReply, ThePapersLabelsInMarkdown) {
  const CanonicalizeReply r = ParseCanonicalizeReply(
      "**Visual cues reasoning:** We look straight down at the table top; no object side is visible.\n"
      "**Spatial data reasoning:** Depth varies only between 0.9 m and 1 m while the width is 1.2m.\n"
      "**Conclusion:** Top-Down");
  EXPECT_EQ(r.angle, ShotAngle::kTopDown);
  EXPECT_THAT(r.visual_reasoning, HasSubstr("straight down"));
  EXPECT_THAT(r.quoted_lengths_m, ElementsAre(DoubleNear(0.9, 1e-12), DoubleNear(1.0, 1e-12), DoubleNear(1.2, 1e-12)));
}

TEST(ParseCanonicalizeReply, ConclusionOnTheNextLineAndProseAround) {
  const CanonicalizeReply r = ParseCanonicalizeReply(
      "Let me think about this.\n\n"
      "Visual cues: the underside of the shelf is visible.\n"
      "Spatial data: heights reach 2 ft above the camera; depth 30 inches to 48\".\n"
      "Conclusion:\n"
      "bottom_up\n\n"
      "I hope this helps!");
  EXPECT_EQ(r.angle, ShotAngle::kBottomUp);
  EXPECT_THAT(r.quoted_lengths_m,
              ElementsAre(DoubleNear(0.6096, 1e-9), DoubleNear(0.762, 1e-9), DoubleNear(1.2192, 1e-9)));
}

TEST(ParseCanonicalizeReply, NegatedAnglesDoNotCount) {
  EXPECT_EQ(ParseCanonicalizeReply("Conclusion: not top-down but horizontal").angle, ShotAngle::kHorizontal);
  EXPECT_EQ(ParseCanonicalizeReply("Final answer: top-down rather than horizontal").angle, ShotAngle::kTopDown);
  EXPECT_EQ(ParseCanonicalizeReply("Camera shot angle - it isn't horizontal, it is bottom-up.").angle,
            ShotAngle::kBottomUp);
}

TEST(ParseCanonicalizeReply, SynonymsWhenThePapersWordsAreAbsent) {
  EXPECT_EQ(ParseCanonicalizeReply("Conclusion: an overhead, bird's-eye view").angle, ShotAngle::kTopDown);
  EXPECT_EQ(ParseCanonicalizeReply("Conclusion: eye-level shot").angle, ShotAngle::kHorizontal);
  EXPECT_EQ(ParseCanonicalizeReply("Conclusion: low angle, looking from below").angle, ShotAngle::kBottomUp);
  EXPECT_EQ(ParseCanonicalizeReply("Conclusion: high, angled view").angle, ShotAngle::kHorizontal);
}

TEST(ParseCanonicalizeReply, WithoutALabelTheLastLineNamingAnAngleConcludes) {
  const CanonicalizeReply r = ParseCanonicalizeReply(
      "The table surface fills the frame and the depth range is small (3 cm).\n"
      "So the photo was taken top-down.\n");
  EXPECT_EQ(r.angle, ShotAngle::kTopDown);
  EXPECT_EQ(r.conclusion, "So the photo was taken top-down.");
  EXPECT_THAT(r.quoted_lengths_m, ElementsAre(DoubleNear(0.03, 1e-12)));
}

TEST(ParseCanonicalizeReply, AmbiguousConclusionIsAnError) {
  const std::string e = ErrorOf([] { ParseCanonicalizeReply("Visual cues: ...\nConclusion: horizontal or top-down"); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'canonicalize'"));
  EXPECT_THAT(e, HasSubstr("more than one shot angle (horizontal, top-down)"));
  EXPECT_THAT(e, HasSubstr("Conclusion: horizontal or top-down"));
}

TEST(ParseCanonicalizeReply, NoConclusionIsAnError) {
  const std::string e =
      ErrorOf([] { ParseCanonicalizeReply("Visual cues: hard to tell.\nSpatial data: 12 cm.\nConclusion: unsure"); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'canonicalize'"));
  EXPECT_THAT(e, HasSubstr("no shot angle concluded"));
  EXPECT_THAT(e, HasSubstr("Conclusion: unsure"));
}

// ---- context -----------------------------------------------------------------

TEST(ParseContextReply, PlainParagraph) {
  EXPECT_EQ(ParseContextReply("  Obj 0 (mug) stands left of Obj 1 (book).\n"), "Obj 0 (mug) stands left of Obj 1 (book).");
}

TEST(ParseContextReply, LabelAndMarkdownAreRemoved) {
  EXPECT_EQ(ParseContextReply("**Context:** The *mug* (Obj 0) is 20 cm left of the book."),
            "The mug (Obj 0) is 20 cm left of the book.");
  EXPECT_EQ(ParseContextReply("Spatial context: three objects on a desk."), "three objects on a desk.");
}

TEST(ParseContextReply, BulletsAndCodeFencesAreStripped) {
  EXPECT_EQ(ParseContextReply("```\n- Obj 0 is in front.\n- Obj 1 is behind it.\n```"),
            "Obj 0 is in front.\nObj 1 is behind it.");
}

TEST(ParseContextReply, EmptyIsAnError) {
  const std::string e = ErrorOf([] { ParseContextReply(" \n```\n```\n"); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'context'"));
  EXPECT_THAT(e, HasSubstr("no context paragraph"));
}

TEST(ParseContextReply, RefusalIsAnError) {
  EXPECT_THAT(ErrorOf([] { ParseContextReply("I\u2019m sorry, I can\u2019t describe people."); }), HasSubstr("declined"));
  const std::string e = ErrorOf([] { ParseContextReply("I'm sorry, but I can't help with that image."); });
  EXPECT_THAT(e, HasSubstr("declined"));
  EXPECT_THAT(e, HasSubstr("I'm sorry, but I can't help"));
}

TEST(ParseContextReply, SorryInsideTheTextIsNoRefusal) {
  EXPECT_NO_THROW(ParseContextReply("The mug sits on a mat that reads 'sorry, closed'."));
}

// ---- answers -------------------------------------------------------------------

TEST(ParseAnswerReply, ReasoningAndAnswerLines) {
  const VlmAnswer a = ParseAnswerReply("Reasoning: Obj 0 has x = -20 cm, Obj 1 x = 15 cm.\nAnswer: Yes, the mug is left.");
  EXPECT_EQ(a.answer, "Yes, the mug is left.");
  EXPECT_EQ(a.reasoning, "Obj 0 has x = -20 cm, Obj 1 x = 15 cm.");
}

TEST(ParseAnswerReply, MarkdownFinalAnswerAndProse) {
  const VlmAnswer a = ParseAnswerReply(
      "Let's compute the distance.\n**Explanation:** the centres differ by 30 and 40 cm.\n**Final answer:** 50 cm\n"
      "Hope that helps.");
  EXPECT_EQ(a.answer, "50 cm");
  EXPECT_EQ(a.reasoning, "the centres differ by 30 and 40 cm.");
}

TEST(ParseAnswerReply, AnswerOnTheNextLine) {
  EXPECT_EQ(ParseAnswerReply("Answer:\n\n  about 1.2 m\n").answer, "about 1.2 m");
}

TEST(ParseAnswerReply, UnlabelledReplyIsTheAnswer) {
  const VlmAnswer a = ParseAnswerReply("The book is taller than the mug.");
  EXPECT_EQ(a.answer, "The book is taller than the mug.");
  EXPECT_EQ(a.reasoning, "");
  EXPECT_EQ(a.reply, "The book is taller than the mug.");
}

TEST(ParseAnswerReply, EmptyIsAnError) {
  const std::string e = ErrorOf([] { ParseAnswerReply("Reasoning: the data is unclear.\nAnswer:"); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'answer'"));
  EXPECT_THAT(e, HasSubstr("no answer"));
}

TEST(ParseAnswerReply, RefusalIsAnError) {
  const std::string e = ErrorOf([] { ParseAnswerReply("Answer: I cannot determine that from the image."); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'answer'"));
  EXPECT_THAT(e, HasSubstr("declined"));
}

// ---- lengths -------------------------------------------------------------------

TEST(FindLengthsM, UnitsToMetres) {
  EXPECT_THAT(FindLengthsM("5 mm, 2.5cm, 1 m, 3 meters, 2 metres, 40 centimeters, 0.1 km, 12 inches, 1 inch, "
                           "2 in., 6\", 3 ft, 2 feet, 1 foot"),
              ElementsAre(DoubleNear(0.005, 1e-12), DoubleNear(0.025, 1e-12), DoubleNear(1, 1e-12),
                          DoubleNear(3, 1e-12), DoubleNear(2, 1e-12), DoubleNear(0.4, 1e-12), DoubleNear(100, 1e-9),
                          DoubleNear(0.3048, 1e-12), DoubleNear(0.0254, 1e-12), DoubleNear(0.0508, 1e-12),
                          DoubleNear(0.1524, 1e-12), DoubleNear(0.9144, 1e-12), DoubleNear(0.6096, 1e-12),
                          DoubleNear(0.3048, 1e-12)));
}

TEST(FindLengthsM, NoUnitNoLength) {
  EXPECT_TRUE(FindLengthsM("3 objects, 12 in the corner, 5 minutes, 7 mice, 2 moles").empty());
  EXPECT_THAT(FindLengthsM("from -12.5 cm to x"), ElementsAre(DoubleNear(-0.125, 1e-12)));
}

}  // namespace
}  // namespace spatialpin
