#include "spatialpin/mesh/primitives.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "spatialpin/geometry/icosphere.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

void RequirePositive(const char* shape, const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("{}: {} must be positive and finite, got {}", shape, what, v));
}

void RequireSegments(const char* shape, int segments) {
  if (segments < 8 || segments % 4 != 0)
    throw Error(fmt::format("{}: segments must be a multiple of 4 and at least 8, got {}", shape, segments));
}

int AddVertex(TriangleMesh& m, double x, double y, double z) {
  m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return static_cast<int>(m.vertices.size()) - 1;
}

// Axis-aligned box [lo, hi], faces outward.
TriangleMesh BoxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    AddVertex(m, (i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  // Vertex index bits: 1 = +x, 2 = +y, 4 = +z.
  m.faces = {{0, 2, 1}, {1, 2, 3},   // -z
             {4, 5, 6}, {5, 7, 6},   // +z
             {0, 1, 4}, {1, 5, 4},   // -y
             {2, 6, 3}, {3, 6, 7},   // +y
             {0, 4, 2}, {2, 4, 6},   // -x
             {1, 3, 5}, {3, 7, 5}};  // +x
  return m;
}

// Ring of `segments` vertices at height z, circumscribed about radius r, with
// vertices at half-step angles so flat sides face ±x and ±y.
std::vector<int> Ring(TriangleMesh& m, double cx, double r, double z, int segments) {
  const double step = 2 * std::numbers::pi / segments;
  const double rv = r / std::cos(step / 2);
  std::vector<int> ring;
  for (int k = 0; k < segments; ++k) {
    const double a = (k + 0.5) * step;
    ring.push_back(AddVertex(m, cx + rv * std::cos(a), rv * std::sin(a), z));
  }
  return ring;
}

// Fan from `centre` over a ring; `up` chooses the winding for a +z or -z face.
void Fan(TriangleMesh& m, int centre, const std::vector<int>& ring, bool up) {
  const int n = static_cast<int>(ring.size());
  for (int k = 0; k < n; ++k) {
    const int a = ring[k], b = ring[(k + 1) % n];
    m.faces.push_back(up ? Eigen::Vector3i(centre, a, b) : Eigen::Vector3i(centre, b, a));
  }
}

TriangleMesh CylinderMesh(double cx, double r, double h, int segments) {
  TriangleMesh m;
  const auto bottom = Ring(m, cx, r, -h / 2, segments);
  const auto top = Ring(m, cx, r, h / 2, segments);
  Fan(m, AddVertex(m, cx, 0, -h / 2), bottom, false);
  Fan(m, AddVertex(m, cx, 0, h / 2), top, true);
  for (int k = 0; k < segments; ++k) {
    const int k1 = (k + 1) % segments;
    m.faces.emplace_back(bottom[k], bottom[k1], top[k1]);
    m.faces.emplace_back(bottom[k], top[k1], top[k]);
  }
  return m;
}

}  // namespace

Primitive MakeBox(double w, double d, double h) {
  RequirePositive("box", "width", w);
  RequirePositive("box", "depth", d);
  RequirePositive("box", "height", h);
  const Eigen::Vector3d half(w / 2, d / 2, h / 2);
  return {BoxMesh(-half, half), Eigen::Vector3d(w, d, h)};
}

Primitive MakeCylinder(double r, double h, int segments) {
  RequirePositive("cylinder", "radius", r);
  RequirePositive("cylinder", "height", h);
  RequireSegments("cylinder", segments);
  return {CylinderMesh(0, r, h, segments), Eigen::Vector3d(2 * r, 2 * r, h)};
}

Primitive MakeSphere(double r, int level) {
  RequirePositive("sphere", "radius", r);
  if (level < 1) throw Error(fmt::format("sphere: icosphere level must be at least 1, got {}", level));
  const Icosphere s = MakeIcosphere(level);
  Primitive p;
  for (const auto& v : s.vertices) AddVertex(p.mesh, r * v.x(), r * v.y(), r * v.z());
  p.mesh.faces = s.faces;
  p.extents = Eigen::Vector3d::Constant(2 * r);
  return p;
}

Primitive MakeCone(double r, double h, int segments) {
  RequirePositive("cone", "radius", r);
  RequirePositive("cone", "height", h);
  RequireSegments("cone", segments);
  Primitive p;
  const auto base = Ring(p.mesh, 0, r, -h / 2, segments);
  Fan(p.mesh, AddVertex(p.mesh, 0, 0, -h / 2), base, false);
  Fan(p.mesh, AddVertex(p.mesh, 0, 0, h / 2), base, true);
  p.extents = Eigen::Vector3d(2 * r, 2 * r, h);
  return p;
}

Primitive MakeMug(double r, double h, int segments) {
  RequirePositive("mug", "radius", r);
  RequirePositive("mug", "height", h);
  RequireSegments("mug", segments);
  const double reach = kMugHandleReach * r, t = kMugHandleThickness * r, hd = kMugHandleDepth * r;
  const double span = kMugHandleSpan * h;
  if (span < 2.5 * t) throw Error(fmt::format("mug: height {} m is too small for a handle on radius {} m", h, r));
  if (hd / 2 > r * std::tan(std::numbers::pi / segments))
    throw Error(fmt::format("mug: {} segments leave no flat side wide enough for the handle", segments));
  const double body_x = -reach / 2;
  const double x0 = body_x + r, x1 = x0 + reach;  // the body's flat +x side, the handle's outer face
  Primitive p;
  p.mesh = CylinderMesh(body_x, r, h, segments);
  p.mesh.Append(BoxMesh({x0, -hd / 2, span / 2 - t}, {x1 - t, hd / 2, span / 2}));    // upper arm
  p.mesh.Append(BoxMesh({x0, -hd / 2, -span / 2}, {x1 - t, hd / 2, -span / 2 + t}));  // lower arm
  p.mesh.Append(BoxMesh({x1 - t, -hd / 2, -span / 2}, {x1, hd / 2, span / 2}));       // upright bar
  p.extents = Eigen::Vector3d(2 * r + reach, 2 * r, h);
  return p;
}

}  // namespace spatialpin
