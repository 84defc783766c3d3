#pragma once

#include <Eigen/Core>

#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// A closed, watertight, outward-facing mesh in its canonical object frame:
// origin at the centre of its axis-aligned bounding box (the OBB centre),
// local x = width, y = depth, z = height (the up axis of the upright shape).
// `extents` are the exact mesh extents (W, D, H) along x, y, z.
struct Primitive {
  TriangleMesh mesh;
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
};

// Round shapes use a polygon circumscribed about the circle of radius r with
// flat sides facing ±x and ±y, so the mesh's bounding box is exactly 2r wide
// (the sizes the ground truth states are the sizes the renderer draws).
// `segments` must be a multiple of 4, at least 8.
Primitive MakeBox(double w, double d, double h);
Primitive MakeCylinder(double r, double h, int segments = 32);
Primitive MakeSphere(double r, int level = 3);  // icosphere; level >= 1 has poles on the axes
Primitive MakeCone(double r, double h, int segments = 32);  // base at z = -h/2, apex at +h/2

// A mug: a closed cylinder body (radius r, height h) with a square-section
// handle on its +x side made of three boxes (two arms and an upright bar) that
// touch the body's flat +x side and each other. Proportions relative to r and h:
inline constexpr double kMugHandleReach = 0.6;      // x reach beyond the body, × r
inline constexpr double kMugHandleThickness = 0.18; // arm/bar thickness in x and z, × r
inline constexpr double kMugHandleDepth = 0.16;     // handle extent in y, × r
inline constexpr double kMugHandleSpan = 0.6;       // handle height, × h, centred on the body
// The bounding box spans the body and the handle, so the body axis sits at
// x = -kMugHandleReach·r/2 and W = (2 + kMugHandleReach)·r, D = 2r, H = h.
Primitive MakeMug(double r, double h, int segments = 32);

}  // namespace spatialpin
