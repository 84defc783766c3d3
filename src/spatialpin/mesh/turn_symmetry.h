#pragma once

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// Whether a turn of the mesh about the axis `axis_world` (a unit vector
// through `center_world`) cannot be seen: its outline around that axis is a
// circle, as for a sphere, or an upright cylinder or cone. Tested on the
// farthest vertex from the axis in each of `sectors` equal angular sectors:
// all within `tolerance` (relative) of their mean. A mesh too coarse to
// tell (a sector without a vertex) does not count as symmetric.
bool TurnInvisibleAbout(const TriangleMesh& mesh_world, const Eigen::Vector3d& center_world,
                        const Eigen::Vector3d& axis_world, int sectors = 12, double tolerance = 0.05);

}  // namespace spatialpin
