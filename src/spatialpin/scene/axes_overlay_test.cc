#include "spatialpin/scene/axes_overlay.h"

#include <cmath>

#include <gtest/gtest.h>

#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// A level camera (horizontal shot): camera = (x_w, -z_w, y_w).
Scene LevelScene() {
  Scene s;
  s.camera = PinholeCamera::FromVerticalFov(60 * M_PI / 180, 320, 240);
  s.world_from_camera = WorldFromCameraForShotAngle(ShotAngle::kHorizontal);
  return s;
}

SceneObject Cube(int id, const Eigen::Vector3d& center_world, double size,
                 const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  SceneObject o;
  o.id = id;
  o.name = "cube";
  o.ok = true;
  o.world_from_object = Rigid3(r, center_world);
  o.size_m = {size, size, size};
  return o;
}

cv::Vec3b At(const cv::Mat& img, double u, double v) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u)));
}

const cv::Vec3b kRed(0, 0, 255), kGreen(0, 255, 0), kBlue(255, 0, 0), kGrey(90, 90, 90);

TEST(AxesOverlay, AxisEndsHaveTheAxisColours) {
  Scene s = LevelScene();
  // 1 m ahead, 0.3 m up, axis-aligned, 0.4 m cube: half-extent 0.2 m.
  s.objects.push_back(Cube(0, {0, 1, 0.3}, 0.4));
  const cv::Mat in(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat out = DrawObjectAxes(in, s);
  const double f = s.camera.fy, cx = s.camera.cx, cy = s.camera.cy;
  // Centre in the camera (0, -0.3, 1); ends (0.2, -0.3, 1), (0, -0.3, 1.2), (0, -0.5, 1).
  EXPECT_EQ(At(out, cx + 0.2 * f, cy - 0.3 * f), kRed);
  EXPECT_EQ(At(out, cx, cy - 0.3 * f / 1.2), kGreen);
  EXPECT_EQ(At(out, cx, cy - 0.5 * f), kBlue);
  // Along the x axis, halfway.
  EXPECT_EQ(At(out, cx + 0.1 * f, cy - 0.3 * f), kRed);
  // Far from any axis nothing changed, and the input is untouched.
  EXPECT_EQ(At(out, 20, 220), kGrey);
  EXPECT_EQ(cv::countNonZero(in.reshape(1) != 90), 0);
  // Some of the id label (white and black) was drawn near the centre.
  const cv::Mat label = out(cv::Rect(static_cast<int>(cx) + 4, static_cast<int>(cy - 0.3 * f) - 16, 14, 14));
  cv::Mat white;
  cv::inRange(label, cv::Scalar(200, 200, 200), cv::Scalar(255, 255, 255), white);
  EXPECT_GT(cv::countNonZero(white), 3);
}

TEST(AxesOverlay, ShortAxesGetTheMinimumLengthAndFailedObjectsAreSkipped) {
  Scene s = LevelScene();
  s.objects.push_back(Cube(0, {0, 1, 0}, 0.01));  // half-extent 5 mm -> drawn 3 cm
  SceneObject failed = Cube(1, {0, 1, -0.3}, 0.4);
  failed.ok = false;
  s.objects.push_back(failed);
  const cv::Mat out = DrawObjectAxes(cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)), s);
  const double f = s.camera.fy, cx = s.camera.cx, cy = s.camera.cy;
  EXPECT_EQ(At(out, cx + 0.03 * f, cy), kRed);
  EXPECT_EQ(At(out, cx, cy + 0.3 * f), kGrey);        // the failed object's centre
  EXPECT_EQ(At(out, cx + 0.1 * f, cy + 0.3 * f), kGrey);  // and its x axis
}

TEST(AxesOverlay, SegmentsBehindTheCameraAreClippedOrSkipped) {
  Scene s = LevelScene();
  // Wholly behind the camera.
  s.objects.push_back(Cube(0, {0, -0.5, 0}, 0.2));
  // Centre 10 cm ahead, 2 cm right; its y axis turned to point at the viewer
  // (rotation 180 degrees about z), so the axis end lies 10 cm behind the camera.
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.objects.push_back(Cube(1, {0.02, 0.1, 0}, 0.4, flip));
  const cv::Mat out = DrawObjectAxes(cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)), s);
  const double f = s.camera.fy, cx = s.camera.cx, cy = s.camera.cy;
  // The clipped y axis runs from the centre's pixel (cx + 0.2 f) to the right
  // edge along row cy (it recedes toward the near plane at x = 0.02 m).
  EXPECT_EQ(At(out, cx + 0.2 * f + 40, cy), kGreen);
  EXPECT_EQ(At(out, 318, cy), kGreen);
  // Points almost on the camera centre or exactly on the near plane do not crash.
  s.objects = {Cube(2, {0, 0.01, 0}, 0.4), Cube(3, {1e-9, 1e-9, 1e-9}, 0.4)};
  EXPECT_NO_THROW(DrawObjectAxes(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0)), s));
}

TEST(AxesOverlay, RejectsWrongImages) {
  const Scene s = LevelScene();
  EXPECT_THROW(DrawObjectAxes(cv::Mat(240, 320, CV_8UC1), s), Error);
  EXPECT_THROW(DrawObjectAxes(cv::Mat(100, 320, CV_8UC3), s), Error);
}

}  // namespace
}  // namespace spatialpin
