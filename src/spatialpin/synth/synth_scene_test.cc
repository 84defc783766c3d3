// Properties of sampled and rendered scenes, checked against geometry computed
// here from the placed meshes (not from the generator's own bookkeeping).
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/synth/ground_truth.h"
#include "spatialpin/synth/scene_render.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin::synth {
namespace {


SynthOptions SmallOptions() {
  SynthOptions o;
  o.width = 240;
  o.height = 180;
  o.min_objects = 3;
  return o;
}

// Nearest hit of the ray t·dir (t > 0) with the mesh, Möller–Trumbore; +inf on a miss.
double RayHit(const TriangleMesh& mesh, const Eigen::Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d s = -a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 0) best = std::min(best, t);
  }
  return best;
}

std::vector<cv::Point2f> FootprintHull(const TriangleMesh& world_mesh) {
  std::vector<cv::Point2f> points, hull;
  for (const auto& v : world_mesh.vertices) points.emplace_back(v.x(), v.y());
  cv::convexHull(points, hull);
  return hull;
}

TEST(SynthScene, CameraFollowsTheShotRanges) {
  const SynthOptions options = SmallOptions();
  int shots[3] = {0, 0, 0};
  for (int i = 0; i < 40; ++i) {
    const SynthScene s = SampleScene(5, i, 0, options);
    ++shots[static_cast<int>(s.shot)];
    const double pitch = s.pitch_rad / kDeg;
    switch (s.shot) {
      case Shot::kHorizontal: EXPECT_LE(pitch, 12.0); EXPECT_LE(-s.table_z, 0.6); break;
      case Shot::kOblique: EXPECT_GE(pitch, 20.0); EXPECT_LE(pitch, 60.0); break;
      case Shot::kTopDown: EXPECT_GE(pitch, 85.0); EXPECT_LE(pitch, 90.0); break;
    }
    EXPECT_GE(s.distance_m, 0.4);
    EXPECT_LE(s.distance_m, 2.5);
    EXPECT_GE(s.fov_v_rad / kDeg, 40.0);
    EXPECT_LE(s.fov_v_rad / kDeg, 75.0);
    EXPECT_NEAR(s.camera.VerticalFov(), s.fov_v_rad, 1e-9);
    // The camera's forward axis points pitch below the horizon, and the world
    // frame is the gravity frame of the shared definition.
    const Eigen::Vector3d forward = s.world_from_camera.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(std::asin(-forward.z()), s.pitch_rad, 1e-9);
    EXPECT_NEAR(forward.x(), 0.0, 1e-9);
    const Rigid3 expected = WorldFromCameraForUp(s.UpCamera());
    EXPECT_LT(AngleBetween(expected.rotation, s.world_from_camera.rotation), 1e-9);
    EXPECT_GE(static_cast<int>(s.objects.size()), options.min_objects);
    EXPECT_LE(static_cast<int>(s.objects.size()), options.max_objects);
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(shots[k], 0) << "shot " << k << " never drawn";
}

TEST(SynthScene, ObjectsRestOnTheTableApartAndInView) {
  const SynthOptions options = SmallOptions();
  int tilted = 0, lying = 0;
  for (int i = 0; i < 30; ++i) {
    const SynthScene s = SampleScene(11, i, 0, options);
    const Rigid3 camera_from_world = s.world_from_camera.Inverse();
    std::vector<std::vector<cv::Point2f>> hulls;
    for (const auto& o : s.objects) {
      const TriangleMesh m = WorldMesh(o);
      const auto [lo, hi] = m.Bounds();
      EXPECT_NEAR(lo.z(), s.table_z, 1e-3) << s.name << " " << o.name;
      const double size = o.primitive.extents.maxCoeff();
      EXPECT_GE(size, 0.03 - 1e-9);
      EXPECT_LE(size, 0.40 + 1e-9);
      for (const auto& v : m.vertices) {
        const Eigen::Vector3d p = camera_from_world * v.cast<double>();
        ASSERT_GT(p.z(), 0);
        EXPECT_TRUE(s.camera.InImage(s.camera.Project(p))) << s.name << " " << o.name;
      }
      hulls.push_back(FootprintHull(m));
      tilted += o.placement == Placement::kTilted;
      lying += o.placement == Placement::kLying;
      if (o.placement == Placement::kTilted) {
        EXPECT_GE(o.lean_rad / kDeg, 10.0);
        EXPECT_LE(o.lean_rad / kDeg, 35.0);
      }
    }
    // Disjoint footprints on the table mean disjoint solids.
    for (size_t a = 0; a < hulls.size(); ++a)
      for (size_t b = a + 1; b < hulls.size(); ++b) {
        std::vector<cv::Point2f> overlap;
        EXPECT_LT(cv::intersectConvexConvex(hulls[a], hulls[b], overlap), 1e-7f) << s.name << " " << a << " " << b;
      }
  }
  EXPECT_GT(tilted, 0);
  EXPECT_GT(lying, 0);
}

TEST(SynthScene, SameSeedSameSceneOtherSeedOther) {
  const SynthOptions options = SmallOptions();
  const SynthScene a = SampleScene(3, 2, 0, options), b = SampleScene(3, 2, 0, options);
  const SynthScene c = SampleScene(4, 2, 0, options);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t k = 0; k < a.objects.size(); ++k)
    EXPECT_EQ(a.objects[k].world_from_object.Matrix(), b.objects[k].world_from_object.Matrix());
  EXPECT_NE(a.distance_m, c.distance_m);
}

TEST(SynthRender, MasksDepthAndCentresAgreeWithTheGeometry) {
  const SynthOptions options = SmallOptions();
  int occluded = 0;
  for (int i = 0; i < 6; ++i) {
    const GeneratedScene g = GenerateScene(21, i, options);
    const SynthScene& s = g.scene;
    const Rigid3 camera_from_world = s.world_from_camera.Inverse();
    std::vector<TriangleMesh> camera_meshes;
    for (const auto& o : s.objects) camera_meshes.push_back(o.primitive.mesh.Transformed(Sim3(camera_from_world * o.world_from_object)));
    for (size_t k = 0; k < s.objects.size(); ++k) {
      const cv::Mat outside = g.exact.visible[k] & ~g.exact.amodal[k];
      EXPECT_EQ(cv::countNonZero(outside), 0) << s.name << " object " << k;
      const Eigen::Vector2d c = s.camera.Project(camera_from_world * g.truth[k].center_world);
      const cv::Point px(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
      ASSERT_TRUE(s.camera.InImage(c));
      EXPECT_EQ(g.exact.amodal[k].at<uint8_t>(px), 255) << s.name << " centre of " << s.objects[k].name;
      occluded += !g.truth[k].occluded_by.empty();
    }
    // Depth at visible pixels equals the perpendicular depth of the nearest
    // ray hit on that object's mesh; the table's pixels lie on the plane.
    const Eigen::Vector3d up = s.UpCamera();
    for (int v = 1; v < s.camera.height; v += 5) {
      for (int u = 2; u < s.camera.width; u += 5) {
        const int id = g.exact.ids.at<int>(v, u);
        const double depth = g.exact.depth_m.at<float>(v, u);
        const Eigen::Vector3d ray = s.camera.BackProject({u, v}, 1.0);  // z = 1
        if (id == kTableId) {
          EXPECT_NEAR(depth, s.table_z / up.dot(ray), 1e-3 * depth) << u << "," << v;
        } else if (id >= 0) {
          EXPECT_NEAR(depth, RayHit(camera_meshes[id], ray), 1e-3) << s.name << " " << u << "," << v;
        } else {
          EXPECT_EQ(depth, 0.0);
        }
      }
    }
  }
  EXPECT_GT(occluded, 0) << "no scene has an occlusion";
}

TEST(SynthTruth, AxesSizesAndTiltFollowThePlacement) {
  const SynthOptions options = SmallOptions();
  for (int i = 0; i < 10; ++i) {
    const GeneratedScene g = GenerateScene(8, i, options);
    for (size_t k = 0; k < g.truth.size(); ++k) {
      const SynthObject& o = g.scene.objects[k];
      const ObjectTruth& t = g.truth[k];
      EXPECT_NEAR((t.axes_world.transpose() * t.axes_world - Eigen::Matrix3d::Identity()).norm(), 0, 1e-9);
      EXPECT_NEAR(t.axes_world.determinant(), 1.0, 1e-9);
      Eigen::Vector3d sorted_size = t.size_m, sorted_extents = o.primitive.extents;
      std::sort(sorted_size.data(), sorted_size.data() + 3);
      std::sort(sorted_extents.data(), sorted_extents.data() + 3);
      EXPECT_NEAR((sorted_size - sorted_extents).norm(), 0, 1e-12);
      // Leaning less than 45° keeps the shape's own up axis as local z.
      if (o.placement != Placement::kLying) {
        EXPECT_NEAR(t.tilt_rad, o.lean_rad, 1e-6) << o.name;
        EXPECT_NEAR(t.size_m.z(), o.primitive.extents.z(), 1e-12);
      }
      EXPECT_NEAR(t.bottom_height_m, 0, 1e-3);
      EXPECT_NEAR(t.visible_fraction, static_cast<double>(t.visible_px) / t.amodal_px, 1e-12);
      EXPECT_GE(t.visible_fraction, kMinVisibleFraction);
    }
  }
}

TEST(SynthOptions, RejectsBadValues) {
  SynthOptions o;
  o.max_objects = 8;
  EXPECT_THROW(o.Validate(), Error);
  o = {};
  o.min_objects = 3;
  o.max_objects = 2;
  EXPECT_THROW(o.Validate(), Error);
  o = {};
  o.depth_noise_rel = -0.1;
  EXPECT_THROW(o.Validate(), Error);
  o = {};
  o.width = 8;
  EXPECT_THROW(SampleScene(1, 0, 0, o), Error);
}

}  // namespace
}  // namespace spatialpin::synth
