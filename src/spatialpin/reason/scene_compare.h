#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "spatialpin/geometry/heading.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/reason/object_association.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// The common frame. Each scene's world frame is its own camera's
// gravity-aligned frame (z up from the support plane or gravity, camera at
// the origin), so the two worlds differ by a rotation about the vertical and
// a translation (4 degrees of freedom); the support planes fix the vertical
// offset (and the shot angles come from each plane directly). The rest is
// found from the objects that did not move: every pair of matched objects
// proposes a yaw and a horizontal shift, the proposal that most objects agree
// with (position, and yaw and tilt where the shape shows them) wins — the
// static majority — and is refined on its agreeing objects. Object motion is
// then expressed in scene A's world frame, with the camera change removed
// ("translation"), and also as the two images show it, camera change kept
// ("apparent": B's own world coordinates minus A's). With fewer than two
// objects agreeing, only the support planes align the worlds (the camera is
// assumed not to have moved sideways or turned), and `camera.source` says so.
struct CompareOptions {
  AssociationOptions association;
  double static_position_m = 0.03;        // position residual of a static object ...
  double static_position_rel = 0.03;      // ... plus this fraction of its distance to the camera
  double static_angle_rad = 10 * 3.14159265358979 / 180;  // yaw/tilt residual of a static object
  // Thresholds for the yes/no flags and the texts.
  double moved_m = 0.02;
  double rotated_rad = 5 * 3.14159265358979 / 180;
  double tilted_rad = 5 * 3.14159265358979 / 180;
};

struct ObjectChange {
  int id_a = 0, id_b = 0;
  std::string name;               // A's name
  Eigen::Vector3d center_a = Eigen::Vector3d::Zero();  // world A
  Eigen::Vector3d center_b = Eigen::Vector3d::Zero();  // B's centre mapped into world A
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();           // world A axes, camera change removed
  Eigen::Vector3d apparent_translation_m = Eigen::Vector3d::Zero();  // camera change kept
  // Rotation about the vertical, counter-clockwise seen from above positive.
  // Box axes repeat every 90 degrees; when W and D differ clearly the swap of
  // W and D tells 90 from 0, so the yaw is known modulo yaw_period_rad (pi or
  // pi/2) and given as the representative of smallest magnitude.
  double yaw_rad = 0;
  double apparent_yaw_rad = 0;
  double yaw_period_rad = 0;
  double tilt_a_rad = 0, tilt_b_rad = 0;
  // The box axes (columns W, D, H) in each image, both in world A's axes:
  // B's with the camera change removed, for turns about the object's own
  // axes, leans and the angles between objects.
  Eigen::Matrix3d axes_a = Eigen::Matrix3d::Identity(), axes_b = Eigen::Matrix3d::Identity();
  // Its outline about the vertical is a circle in both scenes (a sphere, an
  // upright cylinder or cone): a turn about the vertical cannot be seen, so
  // yaw is 0 and it does not count as rotated.
  bool turn_invisible = false;
  bool moved = false, rotated = false, tilt_changed = false;
  bool static_inlier = false;     // one of the objects that aligned the two worlds
  double TiltChange() const { return tilt_b_rad - tilt_a_rad; }
  double Distance() const { return translation_m.norm(); }
};

struct PairChange {
  int id_a1 = 0, id_a2 = 0;  // ids in A
  double distance_a_m = 0, distance_b_m = 0;  // between centres, in each scene
};

struct CameraChange {
  std::string source;  // "static-objects" | "support-plane" | "none"
  int static_objects = 0;
  Rigid3 world_a_from_world_b;
  Rigid3 camera_a_from_camera_b;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  // camera B's position minus A's, world A axes
  double yaw_rad = 0;           // turn about the vertical, counter-clockwise seen from above positive
  double pitch_a_rad = 0, pitch_b_rad = 0;  // shot angle: optical axis below the horizon
  double roll_change_rad = 0;
  double rotation_rad = 0;      // total angle of camera_a_from_camera_b
  bool moved = false;
};

struct SceneChange {
  Association association;
  std::vector<ObjectChange> objects;
  std::vector<PairChange> pairs;
  CameraChange camera;
  std::map<int, std::string> names_a, names_b;  // every object of each scene, for the appeared/disappeared texts
  const ObjectChange* FindByIdA(int id_a) const;
};

SceneChange CompareScenes(const Scene& a, const Scene& b, const std::map<int, Eigen::Vector3d>& colors_a = {},
                          const std::map<int, Eigen::Vector3d>& colors_b = {}, const CompareOptions& options = {});

// schema "spatialpin-change/1": SI values (m, rad) with _cm/_deg copies for people.
nlohmann::json SceneChangeToJson(const SceneChange& change);

}  // namespace spatialpin
