#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

// The paper's (Blender) world frame: x right, y away from the viewer, z up,
// right-handed, camera at the origin.
enum class ShotAngle { kHorizontal, kTopDown, kBottomUp };

std::string ToString(ShotAngle a);
// Accepts "horizontal", "top-down", "bottom-up" (also with '_' or spaces, any
// case); nullopt otherwise.
std::optional<ShotAngle> ParseShotAngle(const std::string& text);

// horizontal: world = (x, z, -y) of camera coordinates;
// top-down:   depth is world -z, so world = (x, -y, -z);
// bottom-up:  depth is world +z, so world = (x, y, z).
Rigid3 WorldFromCameraForShotAngle(ShotAngle angle);

// Gravity-aligned frame: z = the up vector (given in camera coordinates), y =
// the camera's forward axis projected on the plane orthogonal to up, x = y × z.
// When forward is parallel to up (straight top-down or bottom-up) it equals the
// shot-angle frame of that case, so the frame is always defined.
Rigid3 WorldFromCameraForUp(const Eigen::Vector3d& up_camera);

}  // namespace spatialpin
