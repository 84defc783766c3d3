#include "spatialpin/render/rasterizer.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "spatialpin/geometry/icosphere.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

PinholeCamera Camera(double f, double c, int size) {
  PinholeCamera cam;
  cam.fx = cam.fy = f;
  cam.cx = cam.cy = c;
  cam.width = cam.height = size;
  return cam;
}

// A planar quad (two triangles) from four camera-frame corners in order.
TriangleMesh Quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                  const Eigen::Vector3f& d) {
  TriangleMesh m;
  m.vertices = {a, b, c, d};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// Axis-aligned box, outward counter-clockwise faces.
TriangleMesh Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriangleMesh Sphere(int level, float radius) {
  const Icosphere s = MakeIcosphere(level);
  TriangleMesh m;
  for (const auto& v : s.vertices) m.vertices.push_back((radius * v).cast<float>());
  m.faces = s.faces;
  return m;
}

// Pixel (u, v) to camera-frame point at depth z, in float as the tests build meshes.
Eigen::Vector3f At(const PinholeCamera& cam, double u, double v, double z) {
  return cam.BackProject({u, v}, z).cast<float>();
}

cv::Mat Mask(const TriangleMesh& mesh, const PinholeCamera& cam, const Sim3& pose = {}) {
  cv::Mat mask;
  RenderMask(mesh, pose, cam, mask);
  return mask;
}

TEST(Rasterizer, ClosedMeshSatisfiesTheVolumeCheck) {
  // Guards the test meshes themselves: outward faces give positive volume.
  EXPECT_NEAR(Box({0, 0, 0}, {1, 2, 3}).Volume(), 6.0, 1e-9);
  EXPECT_GT(Sphere(2, 1.0f).Volume(), 4.0);
}

TEST(Rasterizer, BoxFrontFaceAreaAndDepth) {
  // Front face z = 1 spans u, v in [21.5, 41.5]: centres 22..41, 20 x 20 pixels.
  const PinholeCamera cam = Camera(100, 31.5, 64);
  const TriangleMesh box = Box({-0.1f, -0.1f, 1.0f}, {0.1f, 0.1f, 1.2f});
  const RenderResult r = Render({{&box, {}, 7}}, cam, {true, true, true, false});
  EXPECT_EQ(cv::countNonZero(r.mask), 400);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(22, 22, 20, 20))), 400);
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      if (r.mask.at<uint8_t>(v, u) == 0) {
        EXPECT_EQ(r.depth.at<float>(v, u), 0.0f);
        EXPECT_EQ(r.ids.at<int32_t>(v, u), -1);
        continue;
      }
      EXPECT_NEAR(r.depth.at<float>(v, u), 1.0f, 1e-6) << u << "," << v;
      EXPECT_EQ(r.ids.at<int32_t>(v, u), 7);
    }
}

TEST(Rasterizer, EdgesThroughPixelCentresFollowTopLeftRule) {
  // Front face exactly on centres 22 and 42: left and top edges own their
  // centres, right and bottom ones do not, so the count is still the area.
  const PinholeCamera cam = Camera(100, 32, 64);
  const TriangleMesh box = Box({-0.1f, -0.1f, 1.0f}, {0.1f, 0.1f, 1.2f});
  const cv::Mat mask = Mask(box, cam);
  EXPECT_EQ(cv::countNonZero(mask), 400);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(22, 22, 20, 20))), 400);

  // Right triangle (10,10) (20,10) (10,20): top and left legs in, hypotenuse
  // u + v = 30 out: rows of 10, 9, ..., 1 pixels.
  TriangleMesh tri;
  tri.vertices = {At(cam, 10, 10, 1), At(cam, 20, 10, 1), At(cam, 10, 20, 1)};
  tri.faces = {{0, 1, 2}};
  const cv::Mat t = Mask(tri, cam);
  EXPECT_EQ(cv::countNonZero(t), 55);
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      const bool inside = u >= 10 && v >= 10 && u + v < 30;
      EXPECT_EQ(t.at<uint8_t>(v, u) != 0, inside) << u << "," << v;
    }
}

TEST(Rasterizer, QuadTrianglesCoverEachPixelOnce) {
  const PinholeCamera cam = Camera(100, 32, 64);
  const Eigen::Vector3f a = At(cam, 10, 10, 1), b = At(cam, 30, 10, 1), c = At(cam, 30, 30, 1),
                        d = At(cam, 10, 30, 1);
  for (bool reversed : {false, true}) {
    TriangleMesh t1, t2;
    t1.vertices = {a, b, c};
    t2.vertices = {a, c, d};
    t1.faces = t2.faces = {reversed ? Eigen::Vector3i(0, 2, 1) : Eigen::Vector3i(0, 1, 2)};
    const cv::Mat m1 = Mask(t1, cam), m2 = Mask(t2, cam);
    EXPECT_EQ(cv::countNonZero(m1 & m2), 0) << "double cover along the diagonal, reversed=" << reversed;
    const cv::Mat both = m1 | m2;
    EXPECT_EQ(cv::countNonZero(both), 400);
    EXPECT_EQ(cv::countNonZero(both(cv::Rect(10, 10, 20, 20))), 400);
    // The diagonal's centres (k, k) belong to one triangle each.
    for (int k = 11; k < 30; ++k) EXPECT_NE(m1.at<uint8_t>(k, k), m2.at<uint8_t>(k, k)) << k;
  }
}

TEST(Rasterizer, SphereSilhouetteMatchesProjectedCircle) {
  // Centred sphere: circle of radius f r / sqrt(d^2 - r^2).
  const PinholeCamera cam = Camera(120, 63.5, 128);
  const TriangleMesh sphere = Sphere(4, 0.3f);
  const double d = 1.2, r = 0.3;
  const cv::Mat mask = Mask(sphere, cam, Sim3(1.0, Eigen::Quaterniond::Identity(), {0, 0, d}));
  const double rho = cam.fx * r / std::sqrt(d * d - r * r);
  EXPECT_NEAR(cv::countNonZero(mask), M_PI * rho * rho, 0.01 * M_PI * rho * rho);
}

TEST(Rasterizer, OffAxisSphereSilhouetteMatchesProjectedEllipse) {
  // Area of the ellipse a sphere (centre c, radius r) projects to:
  // pi fx fy r^2 sqrt(|c|^2 - r^2) / (c_z^2 - r^2)^(3/2).
  const PinholeCamera cam = Camera(120, 63.5, 128);
  const TriangleMesh sphere = Sphere(4, 0.3f);
  const Eigen::Vector3d c(0.35, -0.25, 1.3);
  const double r = 0.3;
  const cv::Mat mask = Mask(sphere, cam, Sim3(1.0, Eigen::Quaterniond::Identity(), c));
  const double area = M_PI * cam.fx * cam.fy * r * r * std::sqrt(c.squaredNorm() - r * r) /
                      std::pow(c.z() * c.z() - r * r, 1.5);
  EXPECT_NEAR(cv::countNonZero(mask), area, 0.01 * area);
  // Per pixel, the silhouette is the set of rays within asin(r/|c|) of the
  // centre's direction, up to the boundary pixels.
  const double cos_half = std::sqrt(1 - r * r / c.squaredNorm());
  int mismatches = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const bool inside = cam.Ray({u, v}).dot(c.normalized()) > cos_half;
      mismatches += inside != (mask.at<uint8_t>(v, u) != 0);
    }
  EXPECT_LT(mismatches, 40);  // the ellipse's perimeter is ~300 pixels
}

TEST(Rasterizer, ZBufferKeepsTheNearerItem) {
  const PinholeCamera cam = Camera(100, 31.5, 64);
  // Near square at z = 1 over u in [11.5, 41.5]; far one at z = 2 over [21.5, 51.5].
  const TriangleMesh near_quad = Quad(At(cam, 11.5, 11.5, 1), At(cam, 41.5, 11.5, 1), At(cam, 41.5, 41.5, 1),
                                      At(cam, 11.5, 41.5, 1));
  const TriangleMesh far_quad = Quad(At(cam, 21.5, 21.5, 2), At(cam, 51.5, 21.5, 2), At(cam, 51.5, 51.5, 2),
                                     At(cam, 21.5, 51.5, 2));
  const RenderItem near_item{&near_quad, {}, 1}, far_item{&far_quad, {}, 2};
  for (bool near_first : {true, false}) {
    const auto items = near_first ? std::vector<RenderItem>{near_item, far_item}
                                  : std::vector<RenderItem>{far_item, near_item};
    const RenderResult r = Render(items, cam, {true, true, true, false});
    EXPECT_EQ(cv::countNonZero(r.mask), 30 * 30 * 2 - 20 * 20);
    EXPECT_EQ(r.ids.at<int32_t>(30, 30), 1);  // overlap
    EXPECT_FLOAT_EQ(r.depth.at<float>(30, 30), 1.0f);
    EXPECT_EQ(r.ids.at<int32_t>(15, 15), 1);  // near only
    EXPECT_EQ(r.ids.at<int32_t>(50, 50), 2);  // far only
    EXPECT_NEAR(r.depth.at<float>(50, 50), 2.0f, 1e-6);
    EXPECT_EQ(cv::countNonZero(r.ids == 1), 900);
    EXPECT_EQ(cv::countNonZero(r.ids == 2), 500);
  }
}

TEST(Rasterizer, TriangleCrossingNearPlaneDrawsItsVisiblePart) {
  // A floor triangle y = 0.3 running from z = 3 to behind the camera. Unclipped,
  // its rear vertex would project above the horizon.
  const PinholeCamera cam = Camera(40, 31.5, 64);
  TriangleMesh floor;
  floor.vertices = {{-1.0f, 0.3f, 3.0f}, {1.0f, 0.3f, 3.0f}, {0.0f, 0.3f, -1.0f}};
  floor.faces = {{0, 1, 2}};
  const RenderResult r = Render({{&floor, {}, 3}}, cam, {true, true, false, false});
  // Independent expectation: cast each pixel's ray onto the plane.
  const auto in_triangle = [](double x, double z) {
    const auto side = [](double ax, double az, double bx, double bz, double px, double pz) {
      return (bx - ax) * (pz - az) - (bz - az) * (px - ax);
    };
    const double s0 = side(-1, 3, 1, 3, x, z), s1 = side(1, 3, 0, -1, x, z), s2 = side(0, -1, -1, 3, x, z);
    return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
  };
  int mismatches = 0, covered = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      const Eigen::Vector3d ray = cam.BackProject({u, v}, 1.0);
      const double t = ray.y() > 0 ? 0.3 / ray.y() : -1.0;
      const bool inside = t > kRenderNearPlaneM && in_triangle(t * ray.x(), t);
      const bool drawn = r.mask.at<uint8_t>(v, u) != 0;
      mismatches += inside != drawn;
      covered += drawn;
      if (inside && drawn) EXPECT_NEAR(r.depth.at<float>(v, u), t, 1e-4 * t) << u << "," << v;
    }
  EXPECT_GT(covered, 500);
  EXPECT_LT(mismatches, 40);  // boundary pixels only
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(0, 0, 64, 32))), 0);  // nothing above the horizon

  TriangleMesh behind = floor;
  for (auto& p : behind.vertices) p.z() = -p.z() - 0.5f;
  behind.vertices[2].z() = -0.1f;
  EXPECT_EQ(cv::countNonZero(Mask(behind, cam)), 0);
}

TEST(Rasterizer, SlantedPlaneDepthIsPerspectiveCorrect) {
  // Square turned 50 degrees about y at (0, 0, 2): depth along each pixel ray
  // z = (n . c) / (n . ray(z = 1)).
  const PinholeCamera cam = Camera(60, 31.5, 64);
  const Eigen::AngleAxisd turn(50.0 * M_PI / 180.0, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d centre(0, 0, 2);
  TriangleMesh square;
  for (const auto& corner : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                             Eigen::Vector2d(-1, 1)})
    square.vertices.push_back((centre + turn * Eigen::Vector3d(0.6 * corner.x(), 0.6 * corner.y(), 0)).cast<float>());
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  const Eigen::Vector3d normal = turn * Eigen::Vector3d::UnitZ();
  const RenderResult r = Render({{&square, {}, 0}}, cam, {true, true, false, false});
  int checked = 0;
  double max_affine_error = 0;
  for (int v = 4; v < 64; v += 5)
    for (int u = 2; u < 64; u += 3) {
      if (r.mask.at<uint8_t>(v, u) == 0) continue;
      const double expected = normal.dot(centre) / normal.dot(cam.BackProject({u, v}, 1.0));
      EXPECT_NEAR(r.depth.at<float>(v, u), expected, 1e-4 * expected) << u << "," << v;
      ++checked;
      // Interpolating z itself linearly in the image would miss by this much.
      max_affine_error = std::max(max_affine_error, std::abs(expected - 2.0));
    }
  EXPECT_GT(checked, 50);
  EXPECT_GT(max_affine_error, 0.3);  // the plane really is slanted across the image
}

TEST(Rasterizer, RenderMaskEqualsRenderMaskLayer) {
  const PinholeCamera cam = Camera(90, 47.5, 96);
  const TriangleMesh sphere = Sphere(3, 0.25f);
  const TriangleMesh box = Box({-0.3f, -0.2f, -0.5f}, {0.3f, 0.2f, 0.5f});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  cv::Mat fast;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(uni(rng), uni(rng), uni(rng), uni(rng)).normalized();
    // Some poses put the box across the near plane, exercising clipping.
    const Sim3 pose(0.5 + 0.5 * (uni(rng) + 1), q, {0.4 * uni(rng), 0.4 * uni(rng), 0.6 + uni(rng) * 0.5});
    for (const TriangleMesh* mesh : {&sphere, &box}) {
      RenderMask(*mesh, pose, cam, fast);
      const RenderResult full = Render({{mesh, pose, 1}}, cam);
      EXPECT_EQ(cv::countNonZero(fast != full.mask), 0) << "trial " << trial;
    }
  }
}

TEST(Rasterizer, MaskMeshKnowsClosedMeshes) {
  EXPECT_TRUE(MaskMesh(Box({0, 0, 0}, {1, 1, 1})).closed());
  const TriangleMesh sphere = Sphere(2, 1.0f);
  EXPECT_TRUE(MaskMesh(sphere).closed());
  TriangleMesh open_box = Box({0, 0, 0}, {1, 1, 1});
  open_box.faces.pop_back();
  EXPECT_FALSE(MaskMesh(open_box).closed());
  TriangleMesh flipped = Box({0, 0, 0}, {1, 1, 1});
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);  // inconsistent winding
  EXPECT_FALSE(MaskMesh(flipped).closed());
  EXPECT_FALSE(MaskMesh(TriangleMesh{}).closed());
}

TEST(Rasterizer, CulledClosedMeshMaskEqualsAllFacesMask) {
  const PinholeCamera cam = Camera(90, 47.5, 96);
  TriangleMesh two_boxes = Box({-0.3f, -0.2f, -0.1f}, {0.0f, 0.2f, 0.1f});  // non-convex union
  two_boxes.Append(Box({-0.1f, -0.05f, -0.3f}, {0.3f, 0.05f, 0.3f}));
  const TriangleMesh sphere = Sphere(3, 0.25f);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1, 1);
  cv::Mat culled, all;
  for (const TriangleMesh* mesh : {static_cast<const TriangleMesh*>(&two_boxes), &sphere}) {
    const MaskMesh prepared(*mesh);
    ASSERT_TRUE(prepared.closed());
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(uni(rng), uni(rng), uni(rng), uni(rng)).normalized();
      // z from 0.05 (camera inside the mesh: culling must stay off) to 1.3.
      const Sim3 pose(1.0, q, {0.2 * uni(rng), 0.2 * uni(rng), 0.675 + 0.625 * uni(rng)});
      RenderMask(prepared, pose, cam, culled);
      RenderMask(*mesh, pose, cam, all);
      EXPECT_EQ(cv::countNonZero(culled != all), 0) << "trial " << trial;
    }
  }
}

TEST(Rasterizer, RenderMaskReusesTheBuffer) {
  const PinholeCamera cam = Camera(50, 31.5, 64);
  const TriangleMesh box = Box({-0.1f, -0.1f, 1.0f}, {0.1f, 0.1f, 1.2f});
  cv::Mat mask;
  RenderMask(box, {}, cam, mask);
  const uint8_t* data = mask.data;
  const TriangleMesh far_box = Box({-0.1f, -0.1f, 3.0f}, {0.1f, 0.1f, 3.2f});
  RenderMask(far_box, {}, cam, mask);
  EXPECT_EQ(mask.data, data);
  EXPECT_EQ(cv::countNonZero(mask), cv::countNonZero(Render({{&far_box, {}, 0}}, cam).mask));
}

TEST(Rasterizer, EmptyMeshGivesEmptyLayers) {
  const PinholeCamera cam = Camera(50, 15.5, 32);
  const TriangleMesh empty;
  cv::Mat mask(5, 5, CV_8U, cv::Scalar(255));
  RenderMask(empty, {}, cam, mask);
  ASSERT_EQ(mask.size(), cv::Size(32, 32));
  EXPECT_EQ(cv::countNonZero(mask), 0);
  const RenderResult r = Render({{&empty, {}, 4}}, cam, {true, true, true, true});
  EXPECT_EQ(cv::countNonZero(r.mask), 0);
  EXPECT_EQ(cv::countNonZero(r.depth), 0);
  EXPECT_EQ(cv::countNonZero(r.ids != -1), 0);
  EXPECT_EQ(cv::countNonZero(r.color.reshape(1)), 0);
  EXPECT_TRUE(Render({}, cam).mask.size() == cv::Size(32, 32));
}

TEST(Rasterizer, FacingFaceIsShadedBrighterThanSlantedFace) {
  const PinholeCamera cam = Camera(100, 31.5, 64);
  // Left quad faces the camera; right one is turned 60 degrees about its vertical axis.
  const TriangleMesh facing = Quad(At(cam, 5, 20, 2), At(cam, 25, 20, 2), At(cam, 25, 40, 2), At(cam, 5, 40, 2));
  const Eigen::Vector3f centre = At(cam, 45, 30, 2);
  const Eigen::Vector3f side = 0.1f * Eigen::Vector3f(std::cos(M_PI / 3), 0, std::sin(M_PI / 3));
  const Eigen::Vector3f up(0, 0.1f, 0);
  const TriangleMesh slanted = Quad(centre - side - up, centre + side - up, centre + side + up, centre - side + up);
  const RenderResult r =
      Render({{&facing, {}, 1, {1.0f, 0.0f, 0.0f}}, {&slanted, {}, 2, {1.0f, 0.0f, 0.0f}}}, cam, {true, false, true, true});
  const cv::Vec3b bright = r.color.at<cv::Vec3b>(30, 15), dim = r.color.at<cv::Vec3b>(30, 45);
  ASSERT_EQ(r.ids.at<int32_t>(30, 15), 1);
  ASSERT_EQ(r.ids.at<int32_t>(30, 45), 2);
  // Red in BGR order, 255 (0.2 + 0.8 |cos|) with the angle between the normal
  // and the direction to the camera.
  const auto expected = [](const TriangleMesh& quad) {
    const Eigen::Vector3f n = (quad.vertices[1] - quad.vertices[0]).cross(quad.vertices[2] - quad.vertices[0]);
    const Eigen::Vector3f centroid = (quad.vertices[0] + quad.vertices[1] + quad.vertices[2]) / 3.0f;
    return 255.0 * (0.2 + 0.8 * std::abs(n.normalized().dot(centroid.normalized())));
  };
  EXPECT_EQ(bright[0], 0);
  EXPECT_EQ(bright[1], 0);
  EXPECT_NEAR(bright[2], expected(facing), 2.0);
  EXPECT_NEAR(dim[2], expected(slanted), 2.0);
  EXPECT_GT(bright[2], dim[2] + 80);
  EXPECT_EQ(r.color.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 0, 0));
}

TEST(Rasterizer, VertexColoursAreInterpolated) {
  const PinholeCamera cam = Camera(100, 31.5, 64);
  TriangleMesh quad = Quad(At(cam, 10, 10, 1), At(cam, 50, 10, 1), At(cam, 50, 50, 1), At(cam, 10, 50, 1));
  // Green on the left edge, blue on the right one.
  quad.vertex_colors = {{0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}};
  const RenderResult r = Render({{&quad, {}, 1, {1, 0, 0}}}, cam, {false, false, false, true});
  const cv::Vec3b left = r.color.at<cv::Vec3b>(30, 11), mid = r.color.at<cv::Vec3b>(30, 30),
                  right = r.color.at<cv::Vec3b>(30, 49);
  EXPECT_EQ(left[2], 0);  // the item colour (red) is not used
  EXPECT_GT(left[1], 200);
  EXPECT_LT(left[0], 20);
  EXPECT_GT(right[0], 200);
  EXPECT_LT(right[1], 20);
  EXPECT_NEAR(mid[0], mid[1], 12);  // halfway between
}

TEST(Rasterizer, BadInputThrows) {
  const PinholeCamera cam = Camera(50, 15.5, 32);
  TriangleMesh bad = Box({-0.1f, -0.1f, 1.0f}, {0.1f, 0.1f, 1.2f});
  bad.faces.push_back({0, 1, 8});
  cv::Mat mask;
  EXPECT_THROW(RenderMask(bad, {}, cam, mask), Error);
  EXPECT_THROW(Render({{&bad, {}, 0}}, cam), Error);
  EXPECT_THROW(Render({{nullptr, {}, 0}}, cam), Error);

  TriangleMesh nan = Box({-0.1f, -0.1f, 1.0f}, {0.1f, 0.1f, 1.2f});
  nan.vertices[3].x() = std::nanf("");
  EXPECT_THROW(RenderMask(nan, {}, cam, mask), Error);
  EXPECT_THROW(RenderMask(Box({0, 0, 1}, {1, 1, 2}), Sim3(0.0, Eigen::Quaterniond::Identity(), {0, 0, 0}), cam, mask),
               Error);
  PinholeCamera no_focal = cam;
  no_focal.fx = 0;
  EXPECT_THROW(RenderMask(Box({0, 0, 1}, {1, 1, 2}), {}, no_focal, mask), Error);
  try {
    Render({{&bad, {}, 9}}, cam);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("face 12"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("id 9"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spatialpin
