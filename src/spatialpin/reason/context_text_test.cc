#include "spatialpin/reason/context_text.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace spatialpin {
namespace {

SceneObject Obj(int id, const std::string& name, const Eigen::Vector3d& c, const Eigen::AngleAxisd& r,
                const Eigen::Vector3d& size) {
  SceneObject o;
  o.id = id;
  o.name = name;
  o.ok = true;
  o.world_from_object = Rigid3(Eigen::Quaterniond(r), c);
  o.size_m = size;
  return o;
}

Scene SmallScene() {
  Scene s;
  s.world_from_camera = Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.4));
  s.objects.push_back(Obj(0, "mug", {0.07, 1.0, 0.09}, Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()),
                          {0.1354, 0.0937, 0.095}));
  // Turned over: y points to the viewer and z down; the rotation leaves ~1e-16
  // components that must print as plain 0.0000.
  s.objects.push_back(Obj(1, "book", {-0.2, 1.1, 0.02}, Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()),
                          {0.2, 0.15, 0.03}));
  SceneObject failed;
  failed.id = 2;
  failed.name = "plate";
  failed.failure_reason = "segmentation: empty mask";
  s.objects.push_back(failed);
  // x = -0.004 cm rounds to an unsigned 0.0.
  s.objects.push_back(Obj(3, "lamp", {-0.00004, 1.0, 0.6}, Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitX()),
                          {0.3, 0.3, 0.5}));
  return s;
}

TEST(ContextText, ExactTextForASmallScene) {
  const Scene s = SmallScene();
  const std::string expected_objects =
      "Obj 0 (mug) spatial context: 3D center: [7.0, 100.0, 9.0] cm; X-axis (right): [0.8660, 0.5000, 0.0000]; "
      "Y-axis (back): [-0.5000, 0.8660, 0.0000]; Z-axis (up): [0.0000, 0.0000, 1.0000]\n"
      "Obj 0 size: 13.54 cm x 9.37 cm x 9.50 cm (WxDxH)\n"
      "Obj 0 closest per direction: left: Obj 1 (29.6 cm); above: Obj 3 (51.5 cm)\n"
      "Obj 1 (book) spatial context: 3D center: [-20.0, 110.0, 2.0] cm; X-axis (right): [1.0000, 0.0000, 0.0000]; "
      "Y-axis (front): [0.0000, -1.0000, 0.0000]; Z-axis (down): [0.0000, 0.0000, -1.0000]\n"
      "Obj 1 size: 20.00 cm x 15.00 cm x 3.00 cm (WxDxH)\n"
      "Obj 1 closest per direction: right: Obj 0 (29.6 cm); above: Obj 3 (62.2 cm)\n"
      "Obj 2 (plate) could not be reconstructed: segmentation: empty mask\n"
      "Obj 3 (lamp) spatial context: 3D center: [0.0, 100.0, 60.0] cm; X-axis (right): [1.0000, 0.0000, 0.0000]; "
      "Y-axis (back): [0.0000, 0.9397, 0.3420]; Z-axis (up): [0.0000, -0.3420, 0.9397]\n"
      "Obj 3 size: 30.00 cm x 30.00 cm x 50.00 cm (WxDxH)\n"
      "Obj 3 closest per direction: below: Obj 0 (51.5 cm)\n";
  EXPECT_EQ(SpatialContextText(s), SpatialContextHeader(s) + expected_objects);
}

TEST(ContextText, HeaderExplainsTheFrameAndPlacesTheCamera) {
  const std::string h = SpatialContextHeader(SmallScene());
  EXPECT_THAT(h, ::testing::HasSubstr("centimetres"));
  EXPECT_THAT(h, ::testing::HasSubstr("right-handed"));
  EXPECT_THAT(h, ::testing::HasSubstr("x-axis [1, 0, 0] points to the right"));
  EXPECT_THAT(h, ::testing::HasSubstr("y-axis [0, 1, 0] points away from the viewer"));
  EXPECT_THAT(h, ::testing::HasSubstr("z-axis [0, 0, 1] points up"));
  EXPECT_THAT(h, ::testing::HasSubstr("The camera is at [0.0, 0.0, 40.0] cm."));
}

TEST(ContextText, LoneObjectSaysItHasNoNeighbours) {
  Scene s;
  s.objects.push_back(Obj(5, "box", {0, 0.5, 0}, Eigen::AngleAxisd::Identity(), {0.1, 0.1, 0.1}));
  EXPECT_THAT(SpatialContextText(s),
              ::testing::HasSubstr("Obj 5 closest per direction: none (no other reconstructed object)\n"));
}

TEST(FormatFixed, NoNegativeZeroNoExponent) {
  EXPECT_EQ(FormatFixed(-1e-17, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-0.04, 1), "0.0");
  EXPECT_EQ(FormatFixed(-0.06, 1), "-0.1");
  EXPECT_EQ(FormatFixed(1e-17, 1), "0.0");
  EXPECT_EQ(FormatFixed(123456789.0, 1), "123456789.0");
  EXPECT_EQ(FormatFixed(9.370000000000001, 2), "9.37");
  EXPECT_EQ(FormatFixed(-12.345, 0), "-12");
}

TEST(AxisDirectionWord, DominantSignedComponent) {
  EXPECT_EQ(AxisDirectionWord({0.9, -0.3, 0.1}), "right");
  EXPECT_EQ(AxisDirectionWord({-0.9, -0.3, 0.1}), "left");
  EXPECT_EQ(AxisDirectionWord({0.1, 0.8, -0.5}), "back");
  EXPECT_EQ(AxisDirectionWord({0.1, -0.8, -0.5}), "front");
  EXPECT_EQ(AxisDirectionWord({0.1, 0.2, 0.97}), "up");
  EXPECT_EQ(AxisDirectionWord({0.1, 0.2, -0.97}), "down");
}

}  // namespace
}  // namespace spatialpin
