#include "spatialpin/reason/question_parse.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/reason/answer_test_scene.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using spatialpin::testing::ErrorOf;

struct Case {
  const char* question;
  const char* family;
  QuestionForm form;
  std::vector<int> ids;
  bool reverse = false;
  int axis = 2, toward = 0;
};

TEST(QuestionParse, TemplatesAcrossPhrasings) {
  const Scene scene = testing::AnswerTestScene();
  using F = QuestionForm;
  const std::vector<Case> cases = {
      // The synth benchmark's phrasings (synth/questions.cc).
      {"Is the red box to the left of the blue box?", "left_of", F::kYesNo, {0, 1}},
      {"Is the red box on the right side of the blue box?", "left_of", F::kYesNo, {0, 1}, true},
      {"From the camera's viewpoint, is the blue box left of the red box?", "left_of", F::kYesNo, {1, 0}},
      {"Which is more to the left, the blue box or the red box?", "left_of", F::kWhich, {1, 0}},
      {"Is the red box further back than the blue box?", "behind", F::kYesNo, {0, 1}},
      {"Is the red box farther away than the blue box?", "behind", F::kYesNo, {0, 1}},
      {"Is the red box closer to the front than the blue box?", "behind", F::kYesNo, {0, 1}, true},
      {"Is the red box nearer than the blue box?", "behind", F::kYesNo, {0, 1}, true},
      {"Which is farther away, the red box or the blue box?", "behind", F::kWhich, {0, 1}},
      {"Is the red box positioned lower than the blue box?", "above", F::kYesNo, {0, 1}, true},
      {"Which is higher, the red box or the blue box?", "above", F::kWhich, {0, 1}},
      {"Does the red box take up less space than the blue box?", "bigger", F::kYesNo, {0, 1}, true},
      {"Is the red box less bulky than the blue box?", "bigger", F::kYesNo, {0, 1}, true},
      {"Does the red box reach higher above the table than the blue box?", "taller", F::kYesNo, {0, 1}},
      {"Does the red box stay lower above the table than the blue box?", "taller", F::kYesNo, {0, 1}, true},
      {"Is the red box thinner than the blue box?", "wider", F::kYesNo, {0, 1}, true},
      {"Is the red box more upright than the green cylinder?", "more_tilted", F::kYesNo, {0, 2}, true},
      {"Is the red box leaning more than the green cylinder?", "more_tilted", F::kYesNo, {0, 2}},
      {"Which is more tilted, the red box or the green cylinder?", "more_tilted", F::kWhich, {0, 2}},
      {"How far is the red box from the blue box?", "distance", F::kNumber, {0, 1}},
      {"Measure the distance from the red box to the blue box.", "distance", F::kNumber, {0, 1}},
      {"What is the relative angle between the red box and the green cylinder?", "angle_between", F::kNumber, {0, 2}},
      {"Measure the angular deviation of the red box and the green cylinder along the vertical axis.", "angle_between",
       F::kNumber, {0, 2}},
      {"Measure the width of the red box.", "width_of", F::kNumber, {0}},
      {"How deep is the red box?", "depth_of", F::kNumber, {0}},
      {"What is the height of the red box?", "height_of", F::kNumber, {0}},
      {"Is the green cylinder standing straight?", "is_tilted", F::kYesNo, {2}, true},
      {"Is the green cylinder leaning?", "is_tilted", F::kYesNo, {2}},
      {"What is the inclination angle of the green cylinder along the vertical axis?", "tilt_angle", F::kNumber, {2}},
      {"How many degrees is the green cylinder tilted from the vertical?", "tilt_angle", F::kNumber, {2}},
      // The paper's other templates and the rest of the families.
      {"Is the green cylinder tilted to the left?", "is_tilted", F::kYesNo, {2}, false, 0, -1},
      {"Is the green cylinder inclined to the back?", "is_tilted", F::kYesNo, {2}, false, 1, +1},
      {"Is the green cylinder more tilted than the red box to the back?", "more_tilted", F::kYesNo, {2, 0}, false, 1, 1},
      {"Is the green cylinder leaning towards the white sphere vertically?", "leaning_toward", F::kYesNo, {2, 3}},
      {"Along which axis (W, D, H) is the green cylinder more tilted?", "tilt_axis", F::kAxis, {2}},
      {"Which object(s) are not upright?", "not_upright", F::kList, {}},
      {"How many object(s) are not upright?", "not_upright", F::kCount, {}},
      {"How many objects are there?", "count_objects", F::kCount, {}},
      {"How many boxes are there?", "count_objects", F::kCount, {0, 1}},
      {"How many degrees is the green cylinder tilted horizontally?", "tilt_angle", F::kNumber, {2}, false, 0, 0},
      {"Calculate the angle of tilt for the green cylinder towards back.", "tilt_angle", F::kNumber, {2}, false, 1, 1},
      {"Measure the tilt of the green cylinder relative to the front.", "tilt_angle", F::kNumber, {2}, false, 1, -1},
      {"What is the angle between the horizontal axis of the red box and the blue box?", "angle_between", F::kNumber,
       {0, 1}, false, 0},
      {"Determine the angular difference between the depth axes of the red box and the blue box.", "angle_between",
       F::kNumber, {0, 1}, false, 1},
      {"Measure the inclination difference along the vertical axis for the red box and the green cylinder.",
       "tilt_difference", F::kNumber, {0, 2}},
      {"How much is the green cylinder inclined along the depth axis compared to the red box?", "tilt_difference",
       F::kNumber, {2, 0}, false, 1, 0},
      {"What is the gap between the surfaces of the red box and the blue box?", "gap", F::kNumber, {0, 1}},
      {"Is the blue box below the red box?", "above", F::kYesNo, {1, 0}, true},
      {"Is the blue box in front of the red box?", "behind", F::kYesNo, {1, 0}, true},
      {"Is the blue box shorter than the red box?", "taller", F::kYesNo, {1, 0}, true},
      {"Is the blue box narrower than the red box?", "wider", F::kYesNo, {1, 0}, true},
      {"Is the blue box smaller than the red box?", "bigger", F::kYesNo, {1, 0}, true},
      {"Which object is the tallest?", "taller", F::kWhich, {}},
      {"Which is the smallest object?", "bigger", F::kWhich, {}, true},
      {"Which object is closest to the red box?", "closest_to", F::kWhich, {0}},
      // Objects by number, and case.
      {"Is object 0 left of obj 1?", "left_of", F::kYesNo, {0, 1}},
      {"IS OBJECT #1 BEHIND obj2?", "behind", F::kYesNo, {1, 2}},
      {"Is #3 to the right of the 2nd object?", "left_of", F::kYesNo, {3, 2}, true},
      {"Is the second object to the left of the first object?", "left_of", F::kYesNo, {2, 1}},
      {"Is the cylinder tilted?", "is_tilted", F::kYesNo, {2}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.question);
    const ParsedQuestion q = ParseQuestion(c.question, scene);
    EXPECT_EQ(q.family, c.family) << q.why_not;
    EXPECT_EQ(q.form, c.form);
    EXPECT_EQ(q.object_ids, c.ids);
    EXPECT_EQ(q.reverse, c.reverse);
    if (q.family == "is_tilted" || q.family == "tilt_angle" || q.family == "more_tilted" ||
        q.family == "angle_between" || q.family == "tilt_difference") {
      EXPECT_EQ(q.axis, c.axis);
      EXPECT_EQ(q.toward, c.toward);
    }
  }
}

TEST(QuestionParse, UnitsAsAsked) {
  const Scene scene = testing::AnswerTestScene();
  EXPECT_EQ(ParseQuestion("How far apart are the red box and the blue box?", scene).length_unit, "cm");
  EXPECT_EQ(ParseQuestion("How far apart are the red box and the blue box in meters?", scene).length_unit, "m");
  EXPECT_EQ(ParseQuestion("How wide is the red box in mm?", scene).length_unit, "mm");
  EXPECT_EQ(ParseQuestion("What is the tilt of the green cylinder in radians?", scene).angle_unit, "rad");
}

TEST(QuestionParse, MentionsPreferTheLongestAndTheWholeName) {
  Scene scene = testing::AnswerTestScene();
  scene.objects[1].name = "box";  // "box" is now a whole name beside "red box"
  EXPECT_THAT(FindObjectMentions("Is the box behind the red box?", scene), ElementsAre(1, 0));
  EXPECT_THAT(FindObjectMentions("is the Red Box near object 3?", scene), ElementsAre(0, 3));
  // Description words pick between objects that share the head noun.
  scene.objects[1].name = "blue box";
  scene.objects[0].description = "a red box standing upright";
  scene.objects[1].description = "a blue box lying flat";
  EXPECT_THAT(FindObjectMentions("Is the standing box left of the flat box?", scene), ElementsAre(0, 1));
  // A name inside a longer name ("dresser" in "dresser mirror") is not a mention of its own.
  scene.objects[0].name = "dresser";
  scene.objects[1].name = "dresser mirror";
  EXPECT_THAT(FindObjectMentions("Is the dresser mirror left of the dresser?", scene), ElementsAre(1, 0));
  EXPECT_THAT(FindObjectMentions("Is the dresser taller than the dresser mirror?", scene), ElementsAre(0, 1));
  EXPECT_THAT(FindObjectMentions("How far is the dresser mirror from object 3?", scene), ElementsAre(1, 3));
}

TEST(QuestionParse, UnknownAndAmbiguousObjectsAreErrorsListingTheScene) {
  const Scene scene = testing::AnswerTestScene();
  const std::string unknown = ErrorOf([&] { ParseQuestion("Is the banana left of the red box?", scene); });
  EXPECT_THAT(unknown, HasSubstr("Is the banana left of the red box?"));
  EXPECT_THAT(unknown, HasSubstr("'banana'"));
  EXPECT_THAT(unknown, HasSubstr("0 red box, 1 blue box"));
  const std::string ambiguous = ErrorOf([&] { ParseQuestion("Is the box left of the green cylinder?", scene); });
  EXPECT_THAT(ambiguous, HasSubstr("'box' could be object 0 (red box) or object 1 (blue box)"));
  const std::string number = ErrorOf([&] { ParseQuestion("Is object 7 left of object 1?", scene); });
  EXPECT_THAT(number, HasSubstr("object 7 is not in the scene"));
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("How tall is the giraffe?", scene); }), HasSubstr("'giraffe'"));
  // A colour the named object does not have is another object, not this one.
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("Is the blue cylinder left of the red box?", scene); }),
              HasSubstr("'blue cylinder'"));
}

TEST(QuestionParse, QuestionsOutsideTheTemplates) {
  const Scene scene = testing::AnswerTestScene();
  for (const char* q : {"What colour is the red box?", "Is it going to rain?", "Describe the scene.",
                        "How many objects are left of the red box?", "Is the image taken from above?",
                        "Could the red box hold the white sphere?"}) {
    SCOPED_TRACE(q);
    const ParsedQuestion p = ParseQuestion(q, scene);
    EXPECT_EQ(p.family, "");
    EXPECT_FALSE(p.why_not.empty());
  }
}

}  // namespace
}  // namespace spatialpin
