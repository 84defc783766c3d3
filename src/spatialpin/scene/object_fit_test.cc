#include "spatialpin/scene/object_fit.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/scene/test_scenes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::Rot;

ObjectObservation Observe(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera) {
  const RenderResult r = testing::RenderOne(mesh, camera_from_object, camera);
  return {camera, r.mask, cv::Mat(), r.depth};
}

TEST(RaycastPlacement, Eq7WithPerpendicularDepth) {
  // A flat mask region with constant depth 0.8 m, off the optical axis: the
  // placement is at camera z = 0.8 m on the ray through the mask centre, so
  // its distance from the camera is longer than 0.8 m.
  const PinholeCamera camera = testing::TestCamera();
  cv::Mat mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  cv::rectangle(mask, cv::Rect(250, 40, 41, 21), 255, cv::FILLED);
  cv::Mat depth(camera.height, camera.width, CV_32F, cv::Scalar(0.8f));
  const Placement p = RaycastPlacement({camera, mask, cv::Mat(), depth});
  EXPECT_NEAR(p.mask_center_px.x(), 270.0, 1e-9);
  EXPECT_NEAR(p.mask_center_px.y(), 50.0, 1e-9);
  EXPECT_NEAR(p.depth_m, 0.8, 1e-6);
  EXPECT_NEAR(p.center_camera.z(), 0.8, 1e-6);
  EXPECT_TRUE(camera.Project(p.center_camera).isApprox(p.mask_center_px, 1e-9));
  EXPECT_GT(p.center_camera.norm(), 0.8 + 1e-3);
}

TEST(RaycastPlacement, MedianIgnoresEdgeAndOutlierPixels) {
  const PinholeCamera camera = testing::TestCamera();
  cv::Mat mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  cv::rectangle(mask, cv::Rect(100, 100, 40, 40), 255, cv::FILLED);
  cv::Mat depth(camera.height, camera.width, CV_32F, cv::Scalar(2.0f));  // background
  depth(cv::Rect(102, 102, 36, 36)).setTo(1.0f);
  depth(cv::Rect(110, 110, 5, 5)).setTo(0.0f);  // holes
  depth(cv::Rect(120, 120, 3, 3)).setTo(0.2f);  // flying pixels
  EXPECT_NEAR(RaycastPlacement({camera, mask, cv::Mat(), depth}).depth_m, 1.0, 1e-6);
}

TEST(RaycastPlacement, NoDepthOrEmptyMaskIsAnError) {
  const PinholeCamera camera = testing::TestCamera();
  cv::Mat mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  cv::Mat depth(camera.height, camera.width, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(RaycastPlacement({camera, mask, cv::Mat(), depth}), Error);
  cv::rectangle(mask, cv::Rect(10, 10, 20, 20), 255, cv::FILLED);
  EXPECT_THROW(RaycastPlacement({camera, mask, cv::Mat(), cv::Mat::zeros(camera.height, camera.width, CV_32F)}), Error);
}

TEST(ScaleCalibration, RecoversAWrongScaleWithinOnePercent) {
  const PinholeCamera camera = testing::TestCamera();
  const Primitive box = MakeBox(0.10, 0.06, 0.04);
  const Sim3 truth(1.0, Rot(30, {1, 1, 0}), {0.02, 0.01, 0.6});
  const ObjectObservation obs = Observe(box.mesh, truth, camera);
  Sim3 guess = truth;
  guess.scale = 0.6;
  FitOptions opt;
  opt.align_depth = false;
  const ScaleCalibration cal = CalibrateScale(box.mesh, guess, obs, opt);
  EXPECT_GE(cal.iterations, 1);
  EXPECT_NEAR(guess.scale, 1.0, 0.015);
  EXPECT_NEAR(cal.ratio, 1.0 / 0.6, 0.03);
  // The paper's single step would already be close; we stop once within 1%.
  Sim3 exact = truth;
  EXPECT_EQ(CalibrateScale(box.mesh, exact, obs, opt).iterations, 0);
}

TEST(ScaleCalibration, GrowthAndShrinkHaveTheirOwnBounds) {
  const PinholeCamera camera = testing::TestCamera();
  const Primitive box = MakeBox(0.10, 0.06, 0.04);
  const Sim3 truth(1.0, Rot(30, {1, 1, 0}), {0.02, 0.01, 0.6});
  const ObjectObservation obs = Observe(box.mesh, truth, camera);
  FitOptions opt;
  opt.align_depth = false;
  opt.max_scale_ratio = 2.0;
  opt.max_scale_growth = 1.2;
  Sim3 small = truth;
  small.scale = 0.6;
  EXPECT_NEAR(CalibrateScale(box.mesh, small, obs, opt).ratio, 1.2, 1e-9);
  EXPECT_NEAR(small.scale, 0.72, 1e-9);
  // Shrinking is bounded by max_scale_ratio alone.
  Sim3 large = truth;
  large.scale = 1.6;
  CalibrateScale(box.mesh, large, obs, opt);
  EXPECT_NEAR(large.scale, 1.0, 0.015);
}

TEST(FitObject, PlacesTheCentreBehindTheVisibleSurface) {
  // Eq. 7 alone puts the centre on the front face; depth alignment and the
  // refinement move it to the true centre.
  const PinholeCamera camera = testing::TestCamera();
  const Primitive box = MakeBox(0.12, 0.08, 0.10);
  const Sim3 truth(1.0, Rot(40, {0.3, 1, 0.2}), {-0.05, 0.03, 0.7});
  const ObjectObservation obs = Observe(box.mesh, truth, camera);
  const Eigen::Quaterniond near_truth = Rot(4, {1, 0, 0}) * truth.rotation;
  // A wrong hypothesis first (width and depth swapped): the fit must not keep it.
  const Eigen::Quaterniond swapped = truth.rotation * Rot(90, {0, 0, 1});
  const FitResult fit = FitObject(box.mesh, {swapped, near_truth}, 1.0, obs);
  EXPECT_LT((fit.placement.center_camera - truth.translation).norm(), 0.1);
  EXPECT_LT((fit.camera_from_object.translation - truth.translation).norm(), 0.004);
  EXPECT_LT(testing::BoxRotationErrorDeg(fit.camera_from_object.rotation.toRotationMatrix(),
                                         truth.rotation.toRotationMatrix()), 1.5);
  EXPECT_NEAR(fit.camera_from_object.scale, 1.0, 0.02);
  EXPECT_GT(fit.final_iou, 0.95);
}

TEST(ContourArcLength, SquarePerimeter) {
  cv::Mat m = cv::Mat::zeros(100, 100, CV_8U);
  cv::rectangle(m, cv::Rect(10, 10, 41, 41), 255, cv::FILLED);
  EXPECT_NEAR(ContourArcLength(m), 160.0, 1e-9);  // contour through pixel centres: 4 x 40
}

}  // namespace
}  // namespace spatialpin
