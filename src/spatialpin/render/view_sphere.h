#pragma once

#include <Eigen/Core>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

// camera_from_object of a camera placed at `center + distance_m * direction`
// (object frame) and looking at `center`, with the object's +z pointing up in
// the image (+y when the view runs along z). The views of template matching:
// one per icosphere direction. Throws spatialpin::Error for a zero or
// non-finite direction or a non-positive distance.
Rigid3 CameraLookingAt(const Eigen::Vector3d& center, const Eigen::Vector3d& direction, double distance_m);

// Distance at which a sphere of radius_m centred on the optical axis just
// fills the narrower image side (its silhouette's diameter equals that side).
double FillingDistance(double radius_m, const PinholeCamera& camera);

}  // namespace spatialpin
