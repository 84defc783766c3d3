#pragma once

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

// Angles of a rotation or a camera in the world frame (z up), independent of
// the camera frame; shared by scene comparison and the synth ground truth.

// The rotation by `rad` about world z, counter-clockwise seen from above.
Eigen::Matrix3d RotationAboutZ(double rad);
// Yaw of a rotation: the angle of the rotation about world z closest to it,
// counter-clockwise seen from above positive.
double YawOf(const Eigen::Matrix3d& r);
// True when an object box's W and D differ by more than 15 %, so that its
// axes tell a 90-degree turn apart.
bool DistinctWd(const Eigen::Vector3d& size_m);
// The period of an object box's turn about the vertical as its axes show it:
// pi when W and D are distinct, else pi/2.
double YawPeriod(const Eigen::Vector3d& size_m);
// Angle of the camera's optical axis below the horizon.
double PitchOf(const Rigid3& world_from_camera);

// An object's change between two poses (columns W, D, H of axes_a and axes_b,
// both in one world frame), about its own W (axis 0) or D (axis 1) axis of the
// first pose: the angle through which its H axis turned in the plane normal
// to that axis (H projected onto that plane). Unsigned.
double TurnAboutOwnAxis(const Eigen::Matrix3d& axes_a, const Eigen::Matrix3d& axes_b, int axis);
// How far an up axis leans along world x (axis 0, + right) or y (axis 1,
// + away from the camera), signed, as seen in the vertical plane of that axis.
double LeanAlong(const Eigen::Vector3d& up, int axis);

}  // namespace spatialpin
