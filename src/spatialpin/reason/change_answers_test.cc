#include "spatialpin/reason/change_answers.h"

#include <cmath>

#include <gtest/gtest.h>

#include "spatialpin/reason/compare_test_scenes.h"

namespace spatialpin {
namespace {

using testing::BoxObject;
using testing::Deg;
using testing::Rz;

// Camera A at the origin over a table 0.5 m below; in B the camera moved
// 0.2 m right and turned 10 degrees clockwise; the red box moved 20 cm left
// and turned 25 degrees clockwise; the red box cover (its name contains
// "red box") stayed; the blue box stayed.
SceneChange MakeChange() {
  const Rigid3 world_a_from_world_b(Rz(Deg(-10)), Eigen::Vector3d(0.2, 0, 0));
  const Rigid3 world_b_from_world_a = world_a_from_world_b.Inverse();
  Scene a = testing::EmptyScene(Deg(30), -0.5), b = testing::EmptyScene(Deg(30), -0.5);
  const Eigen::Vector3d e(0.2, 0.1, 0.1);
  const std::vector<std::pair<std::string, Eigen::Vector3d>> objects = {
      {"red box", {0, 1, -0.45}}, {"red box cover", {0.4, 1.2, -0.45}}, {"blue box", {-0.3, 0.8, -0.45}}};
  for (int k = 0; k < 3; ++k) {
    a.objects.push_back(BoxObject(k, objects[k].first, objects[k].second, Eigen::Matrix3d::Identity(), e));
    const Eigen::Vector3d c = objects[k].second + (k == 0 ? Eigen::Vector3d(-0.2, 0, 0) : Eigen::Vector3d::Zero());
    const Eigen::Matrix3d r = k == 0 ? Rz(Deg(-25)) : Eigen::Matrix3d::Identity();
    b.objects.push_back(BoxObject(k, objects[k].first, world_b_from_world_a * c,
                                  world_b_from_world_a.RotationMatrix() * r, e));
  }
  return CompareScenes(a, b);
}

TEST(AnswerChangeQuestion, HowFarAndWhichWay) {
  const SceneChange c = MakeChange();
  ChangeAnswer a = AnswerChangeQuestion(c, "How far did the red box move?");
  ASSERT_EQ(a.type, "number");
  EXPECT_NEAR(*a.number, 0.2, 1e-9);
  EXPECT_EQ(a.unit, "m");
  EXPECT_EQ(a.text, "20.0 cm");
  EXPECT_NE(a.evidence.find("x -20.0"), std::string::npos) << a.evidence;
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Did the red box move to the left?").yes);
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the red box move to the right?").yes);
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the red box move closer to the camera?").yes);
  EXPECT_EQ(AnswerChangeQuestion(c, "In which direction did the red box move?").text, "left");
  // The longer name is not mistaken for the shorter one inside it.
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Was the red box cover moved?").yes);
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the blue box move?").yes);
}

TEST(AnswerChangeQuestion, Rotation) {
  const SceneChange c = MakeChange();
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Did the red box rotate?").yes);
  const ChangeAnswer deg = AnswerChangeQuestion(c, "By how many degrees did the red box rotate?");
  EXPECT_NEAR(*deg.number, Deg(25), 1e-9);
  EXPECT_EQ(deg.unit, "rad");
  EXPECT_EQ(deg.text, "25.0 deg");
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Seen from above, did the red box rotate clockwise?").yes);
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the red box turn counter-clockwise?").yes);
  EXPECT_EQ(AnswerChangeQuestion(c, "Which way did the red box turn?").text, "clockwise");
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the blue box rotate?").yes);
  // As the images show it, the blue box turned with the camera (10 degrees counter-clockwise).
  EXPECT_NEAR(*AnswerChangeQuestion(c, "In the image, by how many degrees did the blue box rotate?").number, Deg(10), 1e-9);
}

TEST(AnswerChangeQuestion, CameraMostMovedAndDistances) {
  const SceneChange c = MakeChange();
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Did the camera move?").yes);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How far did the camera move?").number, 0.2, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "By how many degrees did the camera turn?").number, Deg(10), 1e-9);
  EXPECT_EQ(AnswerChangeQuestion(c, "Which way did the camera turn?").text, "clockwise");
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How much did the camera's shot angle change?").number, 0, 1e-9);
  const ChangeAnswer most = AnswerChangeQuestion(c, "Which object moved the most?");
  EXPECT_EQ(most.type, "object");
  EXPECT_EQ(*most.object_id, 0);
  EXPECT_EQ(most.text, "the red box");
  // red box 0 -> blue box: from (0.3, 0.2) to (0.1, 0.2) apart.
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Did the distance between the red box and the blue box increase?").yes);
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Did the distance between the blue box and the red box decrease?").yes);
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Are the red box and the red box cover farther apart now?").yes);
}

// The appendix templates a keyword match got wrong: each is read for what it
// asks (the component, the image, the quantity, the answer form).
TEST(AnswerChangeQuestion, AppendixTemplatesAskWhatTheySay) {
  const SceneChange c = MakeChange();
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How far does the red box move vertically?").number, 0, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How far does the red box move horizontally?").number, 0.2, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How far does the red box move towards the back?").number, 0, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How far does the red box move towards the left?").number, 0.2, 1e-9);
  const ChangeAnswer angle = AnswerChangeQuestion(c, "Does the angle between the red box and the blue box become smaller?");
  ASSERT_TRUE(angle.yes);
  EXPECT_FALSE(*angle.yes);
  EXPECT_NE(angle.evidence.find("H axes"), std::string::npos) << angle.evidence;
  const ChangeAnswer tilt = AnswerChangeQuestion(c, "Calculate the angle of inclination of the red box in the second image.");
  EXPECT_EQ(tilt.type, "number");
  EXPECT_NEAR(*tilt.number, 0, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "Measure the rotation angle of the red box about its own axis.").number, Deg(25), 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How many degrees does the red box rotate clockwise?").number, Deg(25), 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How many degrees does the red box rotate counterclockwise?").number, 0, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "How many degrees does the red box rotate about its own W axis?").number, 0, 1e-9);
  EXPECT_EQ(AnswerChangeQuestion(c, "Along which axis (W, D, H) does the red box rotate?").text, "H");
  const ChangeAnswer count = AnswerChangeQuestion(c, "How many object(s) rotate?");
  EXPECT_EQ(count.type, "count");
  EXPECT_EQ(*count.count, 1);
  EXPECT_EQ(AnswerChangeQuestion(c, "Which object(s) move?").text, "the red box");
  EXPECT_EQ(*AnswerChangeQuestion(c, "How many objects move?").count, 1);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "What is the new distance between the red box and the blue box in the second image?").number,
              std::hypot(0.1, 0.2), 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "What is the relative movement of the red box with respect to the blue box?").number,
              0.2, 1e-9);
  EXPECT_EQ(AnswerChangeQuestion(c, "Along which axis (W, D, H) does the camera shot angle change?").text, "H");
  EXPECT_FALSE(*AnswerChangeQuestion(c, "Does the camera shot angle change?").yes);
  // The blue box stayed; the images show it moved, because the camera did.
  EXPECT_TRUE(*AnswerChangeQuestion(c, "Does the blue box appear to move in the images?").yes);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "What is the actual move distance of the blue box when accounting for the "
                                       "camera shot angle change?").number,
              0, 1e-9);
  EXPECT_NEAR(*AnswerChangeQuestion(c, "What is the perceived change in orientation of the blue box due to the camera "
                                       "angle change?").number,
              Deg(10), 1e-9);
}

TEST(AnswerChangeQuestion, OtherQuestionsNeedAVlm) {
  const SceneChange c = MakeChange();
  const ChangeAnswer a = AnswerChangeQuestion(c, "What colour is the sky?");
  EXPECT_FALSE(a.answered);
  EXPECT_EQ(a.type, "none");
  EXPECT_NE(a.text.find("needs a VLM"), std::string::npos);
  const auto j = ChangeAnswerToJson(AnswerChangeQuestion(c, "How far did the red box move?"));
  EXPECT_EQ(j["unit"], "m");
  EXPECT_NEAR(j["value_display"].get<double>(), 20, 1e-9);
  EXPECT_EQ(j["unit_display"], "cm");
}

}  // namespace
}  // namespace spatialpin
