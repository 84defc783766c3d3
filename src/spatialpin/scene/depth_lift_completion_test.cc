// Depth-lift's completion of the hidden side for an object resting on its
// support plane, on an exactly ray-cast tabletop.

#include <algorithm>

#include <gtest/gtest.h>

#include "spatialpin/models/backends/tabletop_test_scene.h"
#include "spatialpin/mesh/depth_lift.h"

namespace spatialpin {
namespace {

using testing::TabletopScene;

// Extents of the lifted hull along the table's axes.
Eigen::Vector3d TableExtents(const TabletopScene& s, const TriangleMesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const Eigen::Vector3d p = s.table_from_camera_r * v.cast<double>() + s.camera_in_table;
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  return hi - lo;
}

TEST(DepthLiftSupported, ABoxBehindAnOccluderReachesDownToTheTable) {
  TabletopScene s;
  s.items.push_back({{0.0, 0.10, 0.08}, {0.08, 0.06, 0.16}, cv::Scalar(30, 30, 200)});
  s.items.push_back({{0.0, -0.02, 0.03}, {0.16, 0.04, 0.06}, cv::Scalar(40, 180, 40)});  // hides its foot
  s.Render();
  DepthLiftOptions opt;
  opt.support_plane_camera = s.PlaneCamera();
  const Eigen::Vector3d supported = TableExtents(s, DepthLift(s.camera, s.Mask(0), s.depth_m, opt));
  EXPECT_NEAR(supported.z(), 0.16, 0.01);  // the hidden foot is completed down to the table
  EXPECT_NEAR(supported.x(), 0.08, 0.01);
  EXPECT_NEAR(supported.y(), 0.06, 0.015);
}

TEST(DepthLiftSupported, NothingIsAddedWhereTheSensorSawPast) {
  // A low wide box: mirrored points in front of the visible surface, or
  // over the table the camera sees, are dropped, so the hull stays in the box.
  TabletopScene s;
  s.items.push_back({{0.02, 0.05, 0.03}, {0.14, 0.10, 0.06}, cv::Scalar(30, 30, 200)});
  s.Render();
  DepthLiftOptions opt;
  opt.support_plane_camera = s.PlaneCamera();
  const Eigen::Vector3d e = TableExtents(s, DepthLift(s.camera, s.Mask(0), s.depth_m, opt));
  EXPECT_NEAR(e.x(), 0.14, 0.012);
  EXPECT_NEAR(e.y(), 0.10, 0.015);
  // The mirror of the hidden bottom-front edge lands behind the top (hidden
  // there, so kept): the height errs by under a centimetre.
  EXPECT_NEAR(e.z(), 0.06, 0.01);
}

}  // namespace
}  // namespace spatialpin
