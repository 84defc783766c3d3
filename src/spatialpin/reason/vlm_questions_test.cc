#include "spatialpin/reason/vlm_questions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/reason/compare_test_scenes.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/reason/scripted_vlm_test.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using spatialpin::testing::BoxObject;
using spatialpin::testing::Deg;
using spatialpin::testing::EmptyScene;
using spatialpin::testing::Rz;
using spatialpin::testing::Script;
using spatialpin::testing::ScriptedVlm;
using ::testing::HasSubstr;
using ::testing::Not;

// Three boxes; in B the mug moved 20 cm to the right and the camera is the same.
Scene Before() {
  Scene s = EmptyScene(Deg(30), -0.5);
  s.objects = {BoxObject(0, "mug", {-0.2, 1.0, -0.45}, Rz(0), {0.08, 0.08, 0.1}),
               BoxObject(1, "book", {0.1, 1.2, -0.48}, Rz(Deg(20)), {0.2, 0.15, 0.04}),
               BoxObject(2, "box", {0.3, 0.9, -0.4}, Rz(Deg(-10)), {0.12, 0.1, 0.2})};
  return s;
}
Scene After() {
  Scene s = Before();
  s.objects[0].world_from_object.translation += Eigen::Vector3d(0.2, 0, 0);
  return s;
}

cv::Mat Image(int shade) { return cv::Mat(24, 32, CV_8UC3, cv::Scalar(shade, shade, shade)); }

TEST(VlmQuestions, AChangeQuestionCarriesBothImagesBothContextsAndTheCameraChange) {
  const ScriptedVlm vlm(Script{{"answer_change", {"Reasoning: x grew by 20 cm.\nAnswer: 20 cm"}}});
  const Scene a = Before(), b = After();
  const SceneChange change = CompareScenes(a, b);
  const VlmAnswer answer = AskAboutChange(vlm, Image(10), a, Image(200), b, change, "How far did the mug move?", {});
  EXPECT_EQ(answer.answer, "20 cm");
  ASSERT_EQ(vlm.Requests().size(), 1u);
  const VlmMessage& user = vlm.Requests()[0].messages.back();
  ASSERT_EQ(user.images.size(), 2u);
  EXPECT_THAT(user.text, HasSubstr(SpatialContextText(a)));
  EXPECT_THAT(user.text, HasSubstr(SpatialContextText(b)));
  EXPECT_THAT(user.text, HasSubstr(ChangeContextText(change)));
  EXPECT_THAT(user.text, HasSubstr("Question about the change: How far did the mug move?"));
  EXPECT_EQ(vlm.Requests()[0].messages.front().role, "system");
}

TEST(VlmQuestions, TheChangeTextMatchesObjectsAndTellsTheCameraNotTheAnswers) {
  const SceneChange change = CompareScenes(Before(), After());
  const std::string text = ChangeContextText(change);
  EXPECT_THAT(text, HasSubstr("Obj 0 (mug) in the first image is Obj 0 in the second."));
  EXPECT_THAT(text, HasSubstr("Obj 2 (box) in the first image is Obj 2 in the second."));
  EXPECT_THAT(text, HasSubstr("The camera moved 0.0 cm"));
  EXPECT_THAT(text, HasSubstr("From 2 objects that stayed put"));
  EXPECT_THAT(text, Not(HasSubstr("20.0 cm")));  // the mug's move is the question's to find
}

TEST(VlmQuestions, TheVlmAloneGetsTheImagesAndTheQuestionOnly) {
  const ScriptedVlm vlm(Script{{"answer_image_only", {"Reasoning: it looks small.\nAnswer: 10 cm"}}});
  EXPECT_EQ(AskImageOnly(vlm, {Image(10)}, "How tall is the mug?", {}).answer, "10 cm");
  EXPECT_EQ(AskImageOnly(vlm, {Image(10), Image(20)}, "Did the mug move?", {}).answer, "10 cm");
  ASSERT_EQ(vlm.Requests().size(), 2u);
  EXPECT_EQ(vlm.Requests()[0].messages.back().images.size(), 1u);
  EXPECT_EQ(vlm.Requests()[1].messages.back().images.size(), 2u);
  EXPECT_THAT(vlm.Requests()[1].messages.back().text, HasSubstr("before (the first image) and after"));
  EXPECT_THAT(vlm.Requests()[1].messages.back().text, Not(HasSubstr("spatial context")));
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { AskImageOnly(vlm, {}, "?", {}); }), HasSubstr("expected one image"));
}

TEST(VlmQuestions, AnUnreadableAnswerIsAskedAgainThenFailsNamingTheStage) {
  const ScriptedVlm vlm(Script{{"answer_image_only", {"I'm sorry, I can't help with that."}}});
  const std::string e =
      spatialpin::testing::ErrorOf([&] { AskImageOnly(vlm, {Image(10)}, "How tall is the mug?", {.reprompts = 1}); });
  EXPECT_THAT(e, HasSubstr("the model declined to answer"));
  EXPECT_THAT(e, HasSubstr("(asked 2 times)"));
  ASSERT_EQ(vlm.Requests().size(), 2u);
  EXPECT_THAT(vlm.Requests()[1].messages.back().text, HasSubstr("could not be read"));
}

}  // namespace
}  // namespace spatialpin
