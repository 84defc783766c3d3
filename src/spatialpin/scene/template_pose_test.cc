#include "spatialpin/scene/template_pose.h"

#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/scene/object_fit.h"
#include "spatialpin/scene/test_scenes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::BoxRotationErrorDeg;
using testing::Rot;

TEST(TemplatePose, ViewRotationLooksAtTheObject) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (double roll : {0.0, 0.7, -2.0}) {
    const Eigen::Quaterniond q = CameraFromObjectForView(dir, roll);
    // The direction toward the camera maps to the camera's -z.
    EXPECT_TRUE((q * dir).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_NEAR(q.toRotationMatrix().determinant(), 1.0, 1e-12);
  }
  // Straight above: still a proper rotation.
  const Eigen::Quaterniond top = CameraFromObjectForView(Eigen::Vector3d::UnitZ(), 0.0);
  EXPECT_TRUE((top * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

// Smallest box-symmetric rotation error over the hypotheses.
double BestHypothesisErrorDeg(const TemplatePose& pose, const Eigen::Quaterniond& truth) {
  double best = 1e9;
  for (const auto& q : pose.hypotheses)
    best = std::min(best, BoxRotationErrorDeg(q.toRotationMatrix(), truth.toRotationMatrix()));
  return best;
}

// A silhouette fixes a box's rotation only up to its symmetries, a mirror
// through the plane normal to the view, and near-ties of the loss; so the
// truth must be among the hypotheses at the search's resolution, and the
// mask-and-depth fit (FitObject) picks and sharpens it.
void ExpectRecovered(const Eigen::Vector3d& position) {
  const Primitive box = MakeBox(0.12, 0.06, 0.03);
  const PinholeCamera camera = testing::TestCamera();
  const Eigen::Quaterniond truth = Rot(35, {1, 0.4, 0.2}) * Rot(20, {0, 0, 1});
  const Sim3 camera_from_object(1.0, truth, position);
  const RenderResult r = testing::RenderOne(box.mesh, camera_from_object, camera);
  const TemplatePose pose = EstimateTemplatePose(box.mesh, r.mask, camera);
  EXPECT_TRUE(pose.match.used);
  EXPECT_GT(pose.match.views_scored, 642);
  EXPECT_GE(pose.hypotheses.size(), 2u);
  EXPECT_LT(BestHypothesisErrorDeg(pose, truth), 20.0) << "score " << pose.match.score;

  const FitResult fit = FitObject(box.mesh, pose.hypotheses, 1.0, {camera, r.mask, cv::Mat(), r.depth});
  EXPECT_LT(BoxRotationErrorDeg(fit.camera_from_object.rotation.toRotationMatrix(), truth.toRotationMatrix()), 2.0);
  EXPECT_LT((fit.camera_from_object.translation - position).norm(), 0.003);
}

TEST(TemplatePose, RecoversTheRotationOfABoxOnAxis) { ExpectRecovered({0.0, 0.0, 0.5}); }

TEST(TemplatePose, RecoversTheRotationOfABoxOffAxis) {
  // Near the image corner, ~20 degrees off axis: the mask is rectified into a
  // camera looking along the viewing ray before matching.
  for (const Eigen::Vector3d p : {Eigen::Vector3d(0.05, -0.02, 0.5), Eigen::Vector3d(0.10, -0.05, 0.5),
                                  Eigen::Vector3d(0.17, -0.08, 0.5)})
    ExpectRecovered(p);
}

TEST(TemplatePose, EmptyInputsAreErrors) {
  const Primitive box = MakeBox(0.1, 0.1, 0.1);
  const PinholeCamera camera = testing::TestCamera();
  EXPECT_THROW(EstimateTemplatePose(box.mesh, cv::Mat::zeros(240, 320, CV_8U), camera), Error);
  EXPECT_THROW(EstimateTemplatePose(TriangleMesh{}, cv::Mat::zeros(240, 320, CV_8U), camera), Error);
}

}  // namespace
}  // namespace spatialpin
