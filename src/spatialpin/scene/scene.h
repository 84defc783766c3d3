#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

inline constexpr const char* kSceneSchema = "spatialpin-scene/1";

// How the object's rotation was found (appendix "Object 6D Pose Estimation").
struct TemplateMatch {
  bool used = false;                  // false when the mesh came posed (depth-lift)
  int view_index = -1;                // icosphere vertex of the best view
  Eigen::Vector3d view_direction = Eigen::Vector3d::Zero();  // object-frame unit vector toward the camera
  double inplane_rad = 0;             // in-plane rotation of the best template
  double score = 0;                   // the paper's loss at the argmin (lower is better)
  int views_scored = 0;
};

// One reconstructed object. Frames: world is the scene's world frame (x right,
// y away, z up); object is its local frame (origin = OBB centre, axes =
// assigned OBB axes).
struct SceneObject {
  int id = 0;
  std::string name;
  std::string description;
  bool ok = false;
  std::string failure_reason;         // set when !ok

  Rigid3 world_from_object;           // 6D pose; translation = 3D centre
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // W, D, H along local x, y, z
  double tilt_rad = 0;                // angle between local z and world up

  std::string mesh_source;            // "given", "depth-lift", "reconstructor:<name>"
  std::string mesh_path;              // placed world-frame PLY, relative to the scene folder
  TriangleMesh mesh_world;            // the placed mesh (not serialised; mesh_path holds it)

  TemplateMatch template_match;
  double scale_ratio = 1.0;           // product of the calibration ratios applied
  int scale_iterations = 0;
  Eigen::Vector2d mask_center_px = Eigen::Vector2d::Zero();
  double placement_depth_m = 0;       // metric depth used for the raycast placement

  Eigen::Vector3d Center() const { return world_from_object.translation; }
  Eigen::Vector3d Axis(int i) const { return world_from_object.RotationMatrix().col(i); }
};

struct SupportPlane {
  Eigen::Vector3d up_camera = Eigen::Vector3d::Zero();  // unit normal, camera coordinates, toward the camera side
  double offset_camera = 0;                             // n·p + offset = 0 for points p on the plane (camera frame)
  double height_world = 0;                              // world z of the plane
  int inliers = 0;
};

struct Scene {
  std::string schema = kSceneSchema;
  std::string frame_dir;              // the input frame folder
  PinholeCamera camera;
  Rigid3 world_from_camera;
  std::string frame_source;           // "support-plane", "shot-angle:<angle>", "gravity"
  std::optional<SupportPlane> support_plane;
  Eigen::Vector3d scene_min_m = Eigen::Vector3d::Zero();  // per-axis world min of the back-projected depth
  Eigen::Vector3d scene_max_m = Eigen::Vector3d::Zero();
  std::vector<SceneObject> objects;

  Eigen::Vector3d SceneSize() const { return scene_max_m - scene_min_m; }
  const SceneObject* Find(int id) const;
};

}  // namespace spatialpin
