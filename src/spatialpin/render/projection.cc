#include "spatialpin/render/projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin::raster {

void ValidateRenderCamera(const PinholeCamera& camera, std::string_view what) {
  camera.ValidateIntrinsics(std::string(what));
  if (camera.width > kRenderMaxImageSide || camera.height > kRenderMaxImageSide)
    throw Error(fmt::format("{}: image size {}x{} exceeds the rasterizer's limit of {} pixels a side", what,
                            camera.width, camera.height, kRenderMaxImageSide));
}

void ProjectMesh(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                 std::string_view what, ProjectedMesh& out) {
  const Sim3& pose = camera_from_object;
  if (!(pose.scale > 0) || !std::isfinite(pose.scale) || !pose.translation.allFinite() ||
      !pose.rotation.coeffs().allFinite())
    throw Error(fmt::format("{}: camera_from_object must be finite with a positive scale (scale {})", what,
                            pose.scale));
  // h = K (s R p + t): one 3x4 map per call, applied in float to every vertex.
  Eigen::Matrix<double, 3, 4> rt;
  rt.leftCols<3>() = pose.scale * pose.rotation.toRotationMatrix();
  rt.col(3) = pose.translation;
  const Eigen::Matrix<float, 3, 4> p = (camera.K() * rt).cast<float>();

  const size_t n = mesh.vertices.size();
  out.homogeneous.resize(n);
  out.screen.resize(n);
  float min_z = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    const Eigen::Vector3f h = p.leftCols<3>() * v + p.col(3);
    if (!std::isfinite(h.x() + h.y() + h.z()))
      throw Error(fmt::format("{}: mesh vertex {} ({}, {}, {}) is not finite", what, i, v.x(), v.y(), v.z()));
    out.homogeneous[i] = h;
    out.screen[i] = SnapHomogeneous(h);
    min_z = std::min(min_z, h.z());
  }
  out.all_beyond_near = min_z >= float(kRenderNearPlaneM);
}

void ThrowBadFace(std::string_view what, size_t face, const Eigen::Vector3i& f, size_t vertices) {
  throw Error(fmt::format("{}: face {} ({}, {}, {}) indexes outside the mesh's {} vertices", what, face, f[0], f[1],
                          f[2], vertices));
}

namespace {

// Signed distances to the clip planes in homogeneous image coordinates, each
// >= 0 inside: z >= near, and |u|, |v| <= guard band.
constexpr int kPlanes = 5;
float PlaneDistance(int plane, const Eigen::Vector3f& h) {
  switch (plane) {
    case 0: return h.z() - float(kRenderNearPlaneM);
    case 1: return h.x() + kGuardBandPx * h.z();
    case 2: return kGuardBandPx * h.z() - h.x();
    case 3: return h.y() + kGuardBandPx * h.z();
    default: return kGuardBandPx * h.z() - h.y();
  }
}

// Sutherland-Hodgman against one plane. The crossing point is always computed
// from the inside vertex towards the outside one, so the two faces sharing an
// edge get the same point.
int ClipAgainst(int plane, const ClipVertex* in, int n, ClipVertex* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const float da = PlaneDistance(plane, a.h), db = PlaneDistance(plane, b.h);
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      const ClipVertex& inside = da >= 0 ? a : b;
      const ClipVertex& outside = da >= 0 ? b : a;
      const float di = da >= 0 ? da : db, doutside = da >= 0 ? db : da;
      const float t = di / (di - doutside);
      out[m++] = {inside.h + t * (outside.h - inside.h), inside.bary + t * (outside.bary - inside.bary)};
    }
  }
  return m;
}

}  // namespace

int ClipFace(const Eigen::Vector3f& h0, const Eigen::Vector3f& h1, const Eigen::Vector3f& h2,
             ClipVertex out[kMaxClipVertices]) {
  ClipVertex buffer[kMaxClipVertices];
  ClipVertex* cur = out;
  ClipVertex* next = buffer;
  cur[0] = {h0, Eigen::Vector3f::UnitX()};
  cur[1] = {h1, Eigen::Vector3f::UnitY()};
  cur[2] = {h2, Eigen::Vector3f::UnitZ()};
  int n = 3;
  for (int plane = 0; plane < kPlanes && n > 0; ++plane) {
    bool all_inside = true;
    for (int i = 0; i < n; ++i) all_inside = all_inside && PlaneDistance(plane, cur[i].h) >= 0;
    if (all_inside) continue;
    n = ClipAgainst(plane, cur, n, next);
    std::swap(cur, next);
  }
  if (cur != out)
    for (int i = 0; i < n; ++i) out[i] = cur[i];
  return n;
}

}  // namespace spatialpin::raster
