#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/primitives.h"

namespace spatialpin::synth {

// Placement rules shared by single scenes and before/after pairs: the least
// clearance between two objects' footprint discs, and that every vertex of an
// object is at least 5 cm in front of the camera and 2 px inside the image.
inline constexpr double kFootprintGapM = 0.005;
bool InsideImage(const TriangleMesh& mesh, const Rigid3& camera_from_object, const PinholeCamera& camera);

// What `spatialpin synth` may vary. The realism knobs degrade only the written
// depth and masks; the ground truth stays exact.
struct SynthOptions {
  int width = 640, height = 480;
  int min_objects = 1, max_objects = 7;
  double depth_noise_rel = 0;    // Gaussian depth noise, std = depth_noise_rel × depth
  double depth_scale_error = 0;  // one factor per scene from [1 - e, 1 + e] multiplies the depth
  int mask_erode_px = 0;         // applied to the written visible and amodal masks
  int mask_dilate_px = 0;
  // Throws spatialpin::Error naming the option when a value is out of range.
  void Validate() const;
};

enum class Shot { kHorizontal, kOblique, kTopDown };
enum class Shape { kBox, kCylinder, kSphere, kCone, kMug };
enum class Placement { kUpright, kTilted, kLying };
std::string ToString(Shot s);
std::string ToString(Shape s);
std::string ToString(Placement p);

struct NamedColor {
  std::string name;
  Eigen::Vector3f rgb;  // [0, 1]
};
// red, green, blue, yellow, orange, purple, white, black, brown, pink, grey, cyan.
const std::vector<NamedColor>& Palette();

struct SynthObject {
  int id = 0;
  Shape shape = Shape::kBox;
  NamedColor color;
  std::string name;          // "<colour> <shape>", unique in the scene
  Placement placement = Placement::kUpright;
  Primitive primitive;       // canonical mesh (origin = OBB centre) and W×D×H
  Rigid3 world_from_object;  // pose of the canonical mesh
  double lean_rad = 0;       // the sampled rotation away from upright (0 upright, 10–35° tilted, 90° lying)
};

// One generated scene, in the gravity-aligned world frame with the camera at
// the origin (WorldFromCameraForUp): z up, y the camera's forward direction
// projected on the table, x right. The table is the plane z = table_z.
struct SynthScene {
  int index = 0;
  std::string name;            // "scene_0007"
  Shot shot = Shot::kOblique;
  double pitch_rad = 0;        // camera looks this far below the horizon
  double fov_v_rad = 0;
  double distance_m = 0;       // camera to the scene centre on the table
  PinholeCamera camera;
  Rigid3 world_from_camera;
  double table_z = 0;          // -(camera height)
  Eigen::Vector2d scene_center_xy = Eigen::Vector2d::Zero();
  double depth_scale_factor = 1.0;  // the depth-scale error drawn for this scene
  bool checker_table = false;       // table texture: checker, else wood stripes
  std::vector<SynthObject> objects;

  Eigen::Vector3d UpCamera() const;  // world up in camera coordinates
};

// Samples scene `index` of a run seeded with `seed`; `attempt` re-draws it
// (the caller asks for another attempt when rendering shows a hidden object).
// Throws spatialpin::Error when no layout satisfies the options.
SynthScene SampleScene(uint64_t seed, int index, int attempt, const SynthOptions& options);

}  // namespace spatialpin::synth
