#pragma once

// Internal to render/: vertex projection and near-plane / guard-band clipping
// shared by Render and RenderMask.

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"
#include "spatialpin/render/raster_triangle.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin::raster {

// Marks a vertex that the fast path cannot draw: in front of the near plane or
// outside the guard band. Faces using it go through ClipFace.
inline constexpr int32_t kNeedsClipping = INT32_MIN;

// Pixel position of h = (fx x + cx z, fy y + cy z, z) snapped to subpixels,
// or kNeedsClipping in x when h is in front of the near plane or outside the
// guard band. Every path snaps through here, so a vertex shared by a clipped
// and an unclipped face lands on the same subpixel.
inline ScreenVertex SnapHomogeneous(const Eigen::Vector3f& h) {
  if (!(h.z() >= float(kRenderNearPlaneM))) return {kNeedsClipping, 0};
  const float inv_z = 1.0f / h.z();
  const float u = h.x() * inv_z, v = h.y() * inv_z;
  if (!(std::abs(u) <= kGuardBandPx && std::abs(v) <= kGuardBandPx)) return {kNeedsClipping, 0};
  return {SnapToSubpixel(u), SnapToSubpixel(v)};
}

// The same for a vertex ClipFace produced: on the clip planes up to rounding,
// so it is clamped into the guard band rather than rejected.
inline ScreenVertex SnapClipped(const Eigen::Vector3f& h) {
  const float inv_z = 1.0f / std::max(h.z(), float(kRenderNearPlaneM));
  const float u = std::clamp(h.x() * inv_z, -kGuardBandPx, kGuardBandPx);
  const float v = std::clamp(h.y() * inv_z, -kGuardBandPx, kGuardBandPx);
  return {SnapToSubpixel(u), SnapToSubpixel(v)};
}

// A mesh's vertices in homogeneous image coordinates and snapped positions.
struct ProjectedMesh {
  std::vector<Eigen::Vector3f> homogeneous;
  std::vector<ScreenVertex> screen;
  bool all_beyond_near = true;  // no vertex in front of the near plane
};

// Throws spatialpin::Error (prefixed with `what`) when the camera is unusable.
void ValidateRenderCamera(const PinholeCamera& camera, std::string_view what);

// Fills `out`, reusing its storage. Throws for a non-finite or non-positive
// scale pose, or a non-finite vertex.
void ProjectMesh(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                 std::string_view what, ProjectedMesh& out);

// Throws for a face index outside the mesh's vertices.
[[noreturn]] void ThrowBadFace(std::string_view what, size_t face, const Eigen::Vector3i& f, size_t vertices);

inline bool FaceInRange(const Eigen::Vector3i& f, size_t vertices) {
  return static_cast<size_t>(static_cast<uint32_t>(f[0])) < vertices &&
         static_cast<size_t>(static_cast<uint32_t>(f[1])) < vertices &&
         static_cast<size_t>(static_cast<uint32_t>(f[2])) < vertices;
}

// A polygon vertex after clipping: its homogeneous image position and its
// weights over the face's three original vertices (to carry attributes).
struct ClipVertex {
  Eigen::Vector3f h;
  Eigen::Vector3f bary;
};
inline constexpr int kMaxClipVertices = 8;  // a triangle cut by five planes

// Clips the face (h0, h1, h2) to z >= kRenderNearPlaneM and the guard band;
// returns the vertex count of the convex polygon left (0 if none).
int ClipFace(const Eigen::Vector3f& h0, const Eigen::Vector3f& h1, const Eigen::Vector3f& h2,
             ClipVertex out[kMaxClipVertices]);

// Calls tri(s0, s1, s2, clip) for the screen triangles of face (i0, i1, i2):
// the face itself with clip == nullptr, or, when it needs clipping, the fan of
// its clipped polygon with clip pointing at the three ClipVertex of each.
template <class TriFn>
inline void ForEachFaceTriangle(const ProjectedMesh& pm, int i0, int i1, int i2, TriFn&& tri) {
  const ScreenVertex s0 = pm.screen[i0], s1 = pm.screen[i1], s2 = pm.screen[i2];
  if (s0.x != kNeedsClipping && s1.x != kNeedsClipping && s2.x != kNeedsClipping) {
    tri(s0, s1, s2, nullptr);
    return;
  }
  ClipVertex poly[kMaxClipVertices];
  const int n = ClipFace(pm.homogeneous[i0], pm.homogeneous[i1], pm.homogeneous[i2], poly);
  if (n < 3) return;
  ScreenVertex snapped[kMaxClipVertices];
  for (int k = 0; k < n; ++k) snapped[k] = SnapClipped(poly[k].h);
  for (int k = 1; k + 1 < n; ++k) {
    const ClipVertex fan[3] = {poly[0], poly[k], poly[k + 1]};
    tri(snapped[0], snapped[k], snapped[k + 1], fan);
  }
}

}  // namespace spatialpin::raster
