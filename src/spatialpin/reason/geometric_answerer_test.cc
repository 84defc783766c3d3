#include "spatialpin/reason/geometric_answerer.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/reason/answer_test_scene.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using spatialpin::testing::ErrorOf;

class GeometricAnswerer : public ::testing::Test {
 protected:
  Answer Ask(const std::string& q) { return AnswerGeometric(scene_, q); }
  bool Yes(const std::string& q) {
    const Answer a = Ask(q);
    EXPECT_EQ(a.type, Answer::Type::kYesNo) << q << ": " << a.text;
    return a.yes.value_or(false);
  }
  int Which(const std::string& q) {
    const Answer a = Ask(q);
    EXPECT_EQ(a.type, Answer::Type::kObject) << q << ": " << a.text;
    return a.object_ids.empty() ? -1 : a.object_ids[0];
  }
  double Value(const std::string& q) {
    const Answer a = Ask(q);
    EXPECT_EQ(a.type, Answer::Type::kNumber) << q << ": " << a.text;
    return a.value_si.value_or(NAN);
  }
  Scene scene_ = testing::AnswerTestScene();
};

TEST_F(GeometricAnswerer, PairwiseRelationsBothWays) {
  EXPECT_TRUE(Yes("Is the red box to the left of the blue box?"));
  EXPECT_FALSE(Yes("Is the red box to the right of the blue box?"));
  EXPECT_FALSE(Yes("Is the blue box left of the red box?"));
  EXPECT_TRUE(Yes("Is the blue box behind the red box?"));
  EXPECT_TRUE(Yes("Is the green cylinder in front of the red box?"));  // y 0.8 < 1.0
  EXPECT_TRUE(Yes("Is the red box above the blue box?"));              // centre z 0.1 > 0.05
  EXPECT_TRUE(Yes("Is the blue box below the red box?"));
  EXPECT_TRUE(Yes("Is the blue box bigger than the red box?"));        // 6000 vs 2000 cm³
  EXPECT_TRUE(Yes("Is the red box smaller than the blue box?"));
  EXPECT_TRUE(Yes("Is the red box taller than the blue box?"));        // top 20 vs 10 cm
  EXPECT_TRUE(Yes("Is the blue box shorter than the red box?"));
  EXPECT_TRUE(Yes("Is the blue box wider than the red box?"));         // W 30 vs 10 cm
  EXPECT_TRUE(Yes("Is the red box narrower than the blue box?"));
  EXPECT_TRUE(Yes("Is the blue box deeper than the red box?"));        // D 20 vs 10 cm
  EXPECT_TRUE(Yes("Is the green cylinder more tilted than the red box?"));
  EXPECT_TRUE(Yes("Is the red box straighter than the green cylinder?"));
  EXPECT_TRUE(Yes("Is the green cylinder more tilted than the red box to the right?"));
  EXPECT_FALSE(Yes("Is the green cylinder more tilted than the red box to the back?"));
}

TEST_F(GeometricAnswerer, WhichAmongTwoOrAll) {
  EXPECT_EQ(Which("Which is more to the left, the blue box or the red box?"), 0);
  EXPECT_EQ(Which("Which is farther away, the red box or the blue box?"), 1);
  EXPECT_EQ(Which("Which is more tilted, the red box or the green cylinder?"), 2);
  // The tilted cylinder's rim reaches 0.1 cos 30° + 0.05 sin 30° above its centre: 21.2 cm, above the red box's 20.
  EXPECT_EQ(Which("Which object is the tallest?"), 2);
  EXPECT_EQ(Which("Which object is the biggest?"), 1);
  EXPECT_EQ(Which("Which object is the smallest?"), 3);  // the sphere: 4/3 π 5³ ≈ 520 cm³
  EXPECT_EQ(Which("Which object is closest to the red box?"), 2);
  EXPECT_EQ(Which("Which object is farthest from the red box?"), 3);
}

TEST_F(GeometricAnswerer, TiltQuestions) {
  EXPECT_TRUE(Yes("Is the green cylinder tilted?"));
  EXPECT_FALSE(Yes("Is the green cylinder upright?"));
  EXPECT_TRUE(Yes("Is the red box upright?"));
  EXPECT_TRUE(Yes("Is the green cylinder tilted to the right?"));
  EXPECT_FALSE(Yes("Is the green cylinder tilted to the left?"));
  EXPECT_FALSE(Yes("Is the green cylinder inclined to the back?"));
  EXPECT_TRUE(Yes("Is the green cylinder leaning toward the white sphere?"));   // the sphere lies 7° off +x
  EXPECT_FALSE(Yes("Is the green cylinder leaning toward the red box?"));       // 135° off
  EXPECT_FALSE(Yes("Is the red box leaning toward the blue box?"));             // upright
  EXPECT_NEAR(Value("What is the tilt of the green cylinder?"), M_PI / 6, 1e-9);
  EXPECT_NEAR(Value("How many degrees is the green cylinder tilted horizontally?"), M_PI / 6, 1e-9);
  EXPECT_NEAR(Value("Measure the tilt of the green cylinder toward the left."), -M_PI / 6, 1e-9);
  EXPECT_NEAR(Value("Calculate the angle of tilt for the green cylinder towards back."), 0, 1e-9);
  EXPECT_NEAR(Value("Measure the angle between the red box and the green cylinder."), M_PI / 6, 1e-9);
  EXPECT_NEAR(Value("What is the angle between the depth axes of the red box and the green cylinder?"), 0, 1e-9);
  EXPECT_NEAR(Value("Measure the inclination difference along the vertical axis for the red box and the green "
                    "cylinder."),
              M_PI / 6, 1e-9);
  const Answer axis = Ask("Along which axis (W, D, H) is the green cylinder more tilted?");
  EXPECT_EQ(axis.type, Answer::Type::kAxis);
  EXPECT_EQ(axis.axis, "W");
  const Answer degrees = Ask("How many degrees is the green cylinder tilted from the vertical?");
  EXPECT_EQ(degrees.unit, "deg");
  EXPECT_DOUBLE_EQ(*degrees.reported_value, 30.0);
  EXPECT_THAT(degrees.text, HasSubstr("30°"));
}

TEST_F(GeometricAnswerer, NumbersInSiAndTheAskedUnit) {
  const Answer d = Ask("How far apart are the red box and the blue box?");
  const double expected = std::sqrt(0.4 * 0.4 + 0.3 * 0.3 + 0.05 * 0.05);
  EXPECT_NEAR(*d.value_si, expected, 1e-12);
  EXPECT_EQ(d.unit_si, "m");
  EXPECT_EQ(d.unit, "cm");
  EXPECT_DOUBLE_EQ(*d.reported_value, 50.2);
  EXPECT_THAT(d.text, HasSubstr("50.2 cm"));
  EXPECT_THAT(d.evidence, HasSubstr("red box centre = [-20.0, 100.0, 10.0] cm"));
  const Answer m = Ask("What is the distance between the red box and the blue box in meters?");
  EXPECT_DOUBLE_EQ(*m.reported_value, 0.502);
  EXPECT_NEAR(Value("How wide is the blue box?"), 0.3, 1e-12);
  EXPECT_NEAR(Value("How deep is the blue box?"), 0.2, 1e-12);
  EXPECT_NEAR(Value("How tall is the red box?"), 0.2, 1e-12);
  // Box faces 20 cm apart in x and 15 cm in y: the closest points are two vertical edges, 25 cm apart.
  EXPECT_NEAR(Value("What is the gap between the surfaces of the red box and the blue box?"), 0.25, 1e-6);
}

TEST_F(GeometricAnswerer, WholeSceneQuestions) {
  const Answer list = Ask("Which objects are not upright?");
  EXPECT_EQ(list.type, Answer::Type::kObjects);
  EXPECT_THAT(list.object_ids, ElementsAre(2));
  EXPECT_THAT(list.evidence, HasSubstr("object 4 (yellow mug) not reconstructed"));
  const Answer count = Ask("How many objects are not upright?");
  EXPECT_EQ(count.type, Answer::Type::kCount);
  EXPECT_EQ(*count.value_si, 1);
  const Answer upright = Ask("How many objects are upright?");
  EXPECT_EQ(*upright.value_si, 3);  // the sphere's box counts as upright
  EXPECT_EQ(*Ask("How many objects are there?").value_si, 5);
  EXPECT_EQ(*Ask("How many boxes are in the scene?").value_si, 2);
}

TEST_F(GeometricAnswerer, FailedObjectsAndNonTemplateQuestions) {
  EXPECT_THAT(ErrorOf([&] { Ask("Is the yellow mug left of the red box?"); }),
              HasSubstr("object 4 (yellow mug) could not be reconstructed: segmentation: empty mask"));
  const Answer a = Ask("What colour is the red box?");
  EXPECT_EQ(a.type, Answer::Type::kNotTemplate);
  EXPECT_EQ(a.text, "not a template question: needs a VLM");
  EXPECT_EQ(a.template_family, "");
}

TEST_F(GeometricAnswerer, AnswersWithoutMeshesUseTheBoxes) {
  for (auto& o : scene_.objects) o.mesh_world = TriangleMesh();
  EXPECT_TRUE(Yes("Is the blue box bigger than the red box?"));
  EXPECT_THAT(Ask("Is the blue box bigger than the red box?").evidence, HasSubstr("box W×D×H"));
  EXPECT_NEAR(Value("What is the gap between the surfaces of the red box and the blue box?"), 0.25, 1e-6);
  EXPECT_TRUE(Yes("Is the red box taller than the blue box?"));
}

TEST(MeshSurfaceGap, BoxesSpheresAndOverlap) {
  TriangleMesh a = MakeBox(0.2, 0.2, 0.2).mesh, b = a;
  b.Transform(Sim3(1.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.7, 0, 0)));
  EXPECT_NEAR(MeshSurfaceGap(a, b), 0.5, 1e-6);
  b = a;
  b.Transform(Sim3(1.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0.05, 0)));
  EXPECT_EQ(MeshSurfaceGap(a, b), 0.0);
  // Icospheres of radius 0.1, centres 0.5 apart: 0.3 up to the facets' sag.
  TriangleMesh s = MakeSphere(0.1).mesh, t = s;
  t.Transform(Sim3(1.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.3, 0.4, 0)));
  EXPECT_NEAR(MeshSurfaceGap(s, t), 0.3, 2e-3);
}

class ReadSceneFolderTest : public testing::TempDirTest {};

TEST_F(ReadSceneFolderTest, LoadsThePlacedMeshes) {
  Scene scene = testing::AnswerTestScene();
  scene.camera = PinholeCamera::FromVerticalFov(60.0 * M_PI / 180.0, 64, 48);
  WriteSceneFolder(scene, dir_);
  const Scene read = ReadSceneFolder(dir_);
  ASSERT_EQ(read.objects.size(), scene.objects.size());
  EXPECT_NEAR(read.objects[1].mesh_world.Volume(), 0.3 * 0.2 * 0.1, 1e-6);
  EXPECT_TRUE(read.objects[4].mesh_world.empty());
  EXPECT_TRUE(AnswerGeometric(read, "Is the blue box bigger than the red box?").yes.value());
}

}  // namespace
}  // namespace spatialpin
