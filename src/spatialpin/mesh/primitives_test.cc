#include "spatialpin/mesh/primitives.h"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Every directed edge appears once and its reverse once: closed, two faces per
// edge, consistently oriented.
void ExpectWatertight(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : m.faces)
    for (int i = 0; i < 3; ++i) ++directed[{f[i], f[(i + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << edge.first << "-" << edge.second;
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << "open edge " << edge.first << "-" << edge.second;
  }
}

void ExpectExtents(const Primitive& p) {
  const auto [lo, hi] = p.mesh.Bounds();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(hi[a] - lo[a], p.extents[a], 1e-6) << "axis " << a;
    EXPECT_NEAR(hi[a] + lo[a], 0.0, 1e-6) << "bounding box not centred, axis " << a;
  }
}

// Area of the circumscribed n-gon of apothem r.
double PolygonArea(double r, int n) { return n * r * r * std::tan(std::numbers::pi / n); }

TEST(Primitives, BoxIsExact) {
  const Primitive p = MakeBox(0.3, 0.2, 0.1);
  ExpectWatertight(p.mesh);
  ExpectExtents(p);
  EXPECT_NEAR(p.mesh.Volume(), 0.3 * 0.2 * 0.1, 1e-9);
  EXPECT_EQ(p.extents, Eigen::Vector3d(0.3, 0.2, 0.1));
}

TEST(Primitives, CylinderVolumeAndExtents) {
  const Primitive p = MakeCylinder(0.05, 0.12, 32);
  ExpectWatertight(p.mesh);
  ExpectExtents(p);
  EXPECT_NEAR(p.mesh.Volume(), PolygonArea(0.05, 32) * 0.12, 1e-8);
  const double analytic = std::numbers::pi * 0.05 * 0.05 * 0.12;
  EXPECT_NEAR(p.mesh.Volume() / analytic, 1.0, 0.005);
  EXPECT_NEAR(p.extents.x(), 0.1, 1e-12);
  EXPECT_NEAR(p.extents.z(), 0.12, 1e-12);
}

TEST(Primitives, SphereVolumeWithinDiscretisation) {
  const Primitive p = MakeSphere(0.1, 3);
  ExpectWatertight(p.mesh);
  ExpectExtents(p);
  const double analytic = 4.0 / 3.0 * std::numbers::pi * 1e-3;
  EXPECT_GT(p.mesh.Volume(), 0.98 * analytic);
  EXPECT_LT(p.mesh.Volume(), analytic);  // inscribed: never larger
  EXPECT_EQ(p.extents, Eigen::Vector3d::Constant(0.2));
}

TEST(Primitives, ConeCentredOnItsBoundingBox) {
  const Primitive p = MakeCone(0.04, 0.1, 16);
  ExpectWatertight(p.mesh);
  ExpectExtents(p);
  EXPECT_NEAR(p.mesh.Volume(), PolygonArea(0.04, 16) * 0.1 / 3, 1e-9);
  // The apex is the single top vertex, on the axis.
  int apexes = 0;
  for (const auto& v : p.mesh.vertices)
    if (std::abs(v.z() - 0.05f) < 1e-6f) {
      ++apexes;
      EXPECT_NEAR(std::hypot(v.x(), v.y()), 0.0, 1e-7);
    }
  EXPECT_EQ(apexes, 1);
}

TEST(Primitives, MugHandleOnPlusXAndBoundingBoxCentred) {
  const double r = 0.04, h = 0.1;
  const Primitive p = MakeMug(r, h, 32);
  ExpectWatertight(p.mesh);
  ExpectExtents(p);
  EXPECT_NEAR(p.extents.x(), (2 + kMugHandleReach) * r, 1e-12);
  EXPECT_NEAR(p.extents.y(), 2 * r, 1e-12);
  EXPECT_NEAR(p.extents.z(), h, 1e-12);
  // Parts touch without overlapping, so the volume is the sum of the parts.
  const double reach = kMugHandleReach * r, t = kMugHandleThickness * r, hd = kMugHandleDepth * r;
  const double arms = 2 * (reach - t) * hd * t, bar = t * hd * kMugHandleSpan * h;
  EXPECT_NEAR(p.mesh.Volume(), PolygonArea(r, 32) * h + arms + bar, 1e-9);
  // Only the handle reaches past the body on +x; -x is the bare body.
  const auto [lo, hi] = p.mesh.Bounds();
  EXPECT_NEAR(lo.x(), -reach / 2 - r, 1e-6);
  EXPECT_NEAR(hi.x(), -reach / 2 + r + reach, 1e-6);
}

TEST(Primitives, RejectsBadParameters) {
  EXPECT_THROW(MakeBox(0, 1, 1), Error);
  EXPECT_THROW(MakeCylinder(0.1, -1), Error);
  EXPECT_THROW(MakeCylinder(0.1, 0.1, 6), Error);
  EXPECT_THROW(MakeCone(0.1, 0.1, 10), Error);
  EXPECT_THROW(MakeSphere(0.1, 0), Error);
  EXPECT_THROW(MakeMug(0.1, 0.01), Error);
  EXPECT_THROW(MakeMug(0.1, std::nan("")), Error);
}

}  // namespace
}  // namespace spatialpin
