#include "spatialpin/mesh/depth_lift.h"

#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Analytic depth of a sphere: the nearer ray intersection, as perpendicular depth.
void SphereDepth(const PinholeCamera& camera, const Eigen::Vector3d& c, double r, cv::Mat& mask, cv::Mat& depth) {
  mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = camera.Ray({u, v});
      const double b = d.dot(c), disc = b * b - (c.squaredNorm() - r * r);
      if (disc < 0) continue;
      const double t = b - std::sqrt(disc);
      mask.at<uint8_t>(v, u) = 255;
      depth.at<float>(v, u) = static_cast<float>(t * d.z());
    }
}

TEST(DepthLift, BoxIsCompletedBySymmetry) {
  // A box seen over a corner: its silhouette rim is made of edges surrounding
  // its centre, so the central-symmetry completion recovers it.
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  const Primitive box = MakeBox(0.12, 0.08, 0.06);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const Sim3 camera_from_object(1.0, q, {0.03, 0.0, 0.6});
  RenderItem item;
  item.mesh = &box.mesh;
  item.camera_from_object = camera_from_object;
  RenderLayers layers;
  layers.depth = true;
  const RenderResult r = Render({item}, camera, layers);
  const TriangleMesh m = DepthLift(camera, r.mask, r.depth);
  EXPECT_GT(m.Volume(), 0.0);
  EXPECT_LT((m.Centroid() - camera_from_object.translation).norm(), 0.01);
  EXPECT_NEAR(m.Volume(), 0.12 * 0.08 * 0.06, 0.25 * 0.12 * 0.08 * 0.06);
}

TEST(DepthLift, SphereRimIsExtrapolatedToItsSilhouette) {
  // A smooth rim is seen in front of the true silhouette generator; the
  // sqrt-profile extrapolation of the rim depth brings the centre back to
  // within a few millimetres (without it, ~2 cm short for this 20 px sphere).
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  const Eigen::Vector3d c(0.05, -0.02, 0.6);
  const double r = 0.05;
  cv::Mat mask, depth;
  SphereDepth(camera, c, r, mask, depth);
  const TriangleMesh m = DepthLift(camera, mask, depth);
  ASSERT_FALSE(m.empty());
  EXPECT_GT(m.Volume(), 0.0);  // closed and outward
  const auto [lo, hi] = m.Bounds();
  const Eigen::Vector3d mid = (lo + hi) / 2;
  EXPECT_LT((mid - c).head<2>().norm(), 0.003);
  EXPECT_LT(std::abs(mid.z() - c.z()), 0.008);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(hi[a] - lo[a], 2 * r, 0.25 * r) << a;
}

// A room seen by a camera 0.5 m above its floor, looking level: boxes
// standing on the floor (camera y is down, so an object's height runs
// along -y), rendered with their ids.
struct Room {
  PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  std::vector<Primitive> boxes;
  std::vector<Sim3> poses;
  // w along x, d along z (away from the camera), h up; bottom at
  // `floor_height`. Round: an upright cylinder of diameter w (= d).
  void Add(double w, double d, double h, const Eigen::Vector3d& front_centre, double floor_height = 0,
           bool round = false) {
    boxes.push_back(round ? MakeCylinder(w / 2, h) : MakeBox(w, d, h));
    const Eigen::Quaterniond z_up(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    poses.emplace_back(1.0, z_up, Eigen::Vector3d(front_centre.x(), 0.5 - floor_height - h / 2, front_centre.z() + d / 2));
  }
  Room() {
    floor = MakeBox(8, 8, 0.02);
    floor_pose = Sim3(1.0, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())), {0, 0.51, 4});
  }
  Primitive floor;
  Sim3 floor_pose;
  RenderResult Draw() const {
    std::vector<RenderItem> items;
    for (std::size_t i = 0; i < boxes.size(); ++i) items.push_back({&boxes[i].mesh, poses[i], int(i)});
    items.push_back({&floor.mesh, floor_pose, int(boxes.size())});
    RenderLayers layers;
    layers.depth = layers.ids = true;
    return Render(items, camera, layers);
  }
  static DepthLiftOptions Options() {
    DepthLiftOptions o;
    o.support_plane_camera = Eigen::Vector4d(0, -1, 0, 0.5);  // height = 0.5 - y
    return o;
  }
};

double Extent(const TriangleMesh& m, int axis) {
  const auto [lo, hi] = m.Bounds();
  return hi[axis] - lo[axis];
}

TEST(DepthLift, ObjectAgainstAWallReachesBackToIt) {
  // A night stand's front is all the sensor sees of it; the wall shows all
  // around it 0.45 m behind, within its width: it stands against the wall.
  Room against;
  against.Add(0.6, 0.45, 0.6, {0.2, 0, 2.55});
  against.Add(8, 0.1, 3, {0, 0, 3.0});
  const RenderResult r = against.Draw();
  const TriangleMesh m = DepthLift(against.camera, r.ids == 0, r.depth, Room::Options());
  EXPECT_NEAR(Extent(m, 2), 0.45, 0.04);
  EXPECT_NEAR(Extent(m, 1), 0.6, 0.04);

  // A round stool 2 m in front of the wall (over three widths) stands free:
  // it is completed as itself (at most its diameter deep), not stretched
  // back to the wall.
  Room free_standing;
  free_standing.Add(0.6, 0.6, 0.45, {0.2, 0, 2.55}, 0, true);
  free_standing.Add(8, 0.1, 3, {0, 0, 4.55});
  const RenderResult f = free_standing.Draw();
  EXPECT_LT(Extent(DepthLift(free_standing.camera, f.ids == 0, f.depth, Room::Options()), 2), 0.65);
}

TEST(DepthLift, BackAgainstAWallIsNotMirroredInFrontOfTheObject) {
  // The night stand against the wall again, with a post standing 1 m in
  // front of its middle. Mirrored through the centre (on its front), the
  // back reached at the wall would lie 0.45 m in front of the front, where
  // the post hides it; the front is what the sensor saw, so it stays 0.45 m
  // deep.
  Room room;
  room.Add(0.6, 0.45, 0.6, {0.2, 0, 2.55});
  room.Add(8, 0.1, 3, {0, 0, 3.0});
  room.Add(0.12, 0.12, 1.2, {0.15, 0, 1.55});
  const RenderResult r = room.Draw();
  ASSERT_GT(cv::countNonZero(r.ids == 2), 500);
  const TriangleMesh m = DepthLift(room.camera, r.ids == 0, r.depth, Room::Options());
  EXPECT_NEAR(Extent(m, 2), 0.45, 0.04);
  EXPECT_GT(m.Bounds().first.z(), 2.5);
}

TEST(DepthLift, SilhouetteEndingAboveThePlaneStopsTheDrop) {
  // A round lamp shade on a night stand whose top the camera cannot see: below the
  // shade the stand's front hides everything down to the floor, but the
  // shade's silhouette ends at the stand's top, so the lamp does too.
  Room room;
  room.Add(0.6, 0.45, 0.6, {0.0, 0, 2.55});
  room.Add(0.3, 0.3, 0.25, {0.0, 0, 2.625}, 0.6, true);
  const RenderResult r = room.Draw();
  const cv::Mat lamp = r.ids == 1;
  EXPECT_GT(Extent(DepthLift(room.camera, lamp, r.depth, Room::Options()), 1), 0.7);  // down to the floor
  DepthLiftOptions bounded = Room::Options();
  bounded.silhouette = lamp;
  EXPECT_NEAR(Extent(DepthLift(room.camera, lamp, r.depth, bounded), 1), 0.25, 0.04);
}

TEST(DepthLift, TooFewPixelsIsAnError) {
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 64, 48);
  cv::Mat mask = cv::Mat::zeros(48, 64, CV_8U), depth = cv::Mat::zeros(48, 64, CV_32F);
  mask(cv::Rect(10, 10, 3, 3)).setTo(255);
  depth(cv::Rect(10, 10, 3, 3)).setTo(1.0f);
  EXPECT_THROW(DepthLift(camera, mask, depth), Error);
  mask(cv::Rect(10, 10, 20, 20)).setTo(255);  // plenty of pixels, none with depth
  depth.setTo(0.0f);
  EXPECT_THROW(DepthLift(camera, mask, depth), Error);
}

}  // namespace
}  // namespace spatialpin
