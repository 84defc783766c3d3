// gt.json, schema "spatialpin-synth-gt/1". Units: metres, degrees where the
// key says _deg. Frames: camera = OpenCV (x right, y down, z forward);
// world = gravity-aligned, camera at the origin, z up, y = camera forward
// projected on the table, x right (WorldFromCameraForUp). 4×4 matrices are
// row-major lists of rows, b_from_a maps a-coordinates into b.
// {
//   "schema": "spatialpin-synth-gt/1", "scene": "scene_0003", "seed": 1, "index": 3,
//   "shot": "horizontal" | "oblique" | "top-down", "pitch_deg", "distance_m", "camera_height_m",
//   "camera": {"K": 3×3, "width", "height", "fov_v_deg"},
//   "gravity": {"up_camera": [x, y, z]},                      // unit, camera coordinates
//   "world_from_camera": {"matrix": 4×4, "quaternion_wxyz": [..], "translation": [..]},
//   "table": {"normal_camera", "offset_camera", "normal_world", "offset_world",
//             "texture": "wood" | "checker"},                 // n·p + offset = 0 on the plane
//   "background": "wall",                                     // beyond the table: wall colour, depth 0 (invalid)
//   "depth": {"file": "depth.png", "scale_m": 0.001, "scale_factor", "noise_rel"},
//                                  // written depth = exact × scale_factor (+ noise); GT is exact
//   "masks": {"erode_px", "dilate_px"},                        // applied to the written masks only
//   "objects": [{
//     "id", "name" ("red mug"), "shape", "color", "color_rgb", "description", "placement",
//     "mesh": "meshes/obj_<id>.ply",                           // canonical frame: origin = OBB centre
//     "mesh_extents_m": [..],                                  // of that mesh along its x, y, z
//     "center_world", "center_camera",
//     "world_from_object", "camera_from_object": 4×4,          // pose of the canonical mesh
//     "axes": {"x": [..], "y": [..], "z": [..]},               // world unit vectors, DESIGN.md axis rule
//     "size_m": [W, D, H],                                     // along those axes
//     "tilt_from_vertical_deg",                                // axes.z vs world up
//     "lean_deg",                                              // the shape's natural up axis vs world up
//     "volume_m3", "top_height_m", "bottom_height_m",          // heights above the table
//     "visible_px", "amodal_px", "visible_fraction", "occluded_by": [ids],
//     "box": [x, y, w, h]                                      // of the exact visible mask
//   }]
// }
#include "spatialpin/synth/ground_truth.h"

#include <cmath>
#include <numbers>
#include <string_view>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/obb.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/units.h"

namespace spatialpin::synth {
namespace {


std::string Describe(const SynthObject& o) {
  const char* article = std::string_view("aeiou").find(o.name[0]) != std::string_view::npos ? "an" : "a";
  switch (o.placement) {
    case Placement::kUpright: return fmt::format("{} {} standing upright", article, o.name);
    case Placement::kTilted: return fmt::format("{} {} leaning to one side", article, o.name);
    case Placement::kLying: return fmt::format("{} {} lying on its side", article, o.name);
  }
  return o.name;
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::vector<ObjectTruth> ComputeTruth(const SynthScene& scene, const SceneRender& exact) {
  std::vector<ObjectTruth> truth;
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    const SynthObject& o = scene.objects[k];
    ObjectTruth t;
    t.id = o.id;
    // The analytic box of the placed primitive: canonical axes, exact extents.
    const OrientedBox box{o.world_from_object.translation, o.world_from_object.RotationMatrix(), o.primitive.extents};
    const ObjectAxes axes = AssignObjectAxes(box);
    t.center_world = axes.center;
    t.axes_world = axes.rotation;
    t.size_m = axes.size;
    t.tilt_rad = TiltFromVertical(axes.rotation);
    t.volume_m3 = o.primitive.mesh.Volume();
    const auto [lo, hi] = WorldMesh(o).Bounds();
    t.top_height_m = hi.z() - scene.table_z;
    t.bottom_height_m = lo.z() - scene.table_z;
    t.visible_px = cv::countNonZero(exact.visible[k]);
    t.amodal_px = cv::countNonZero(exact.amodal[k]);
    t.visible_fraction = t.amodal_px > 0 ? static_cast<double>(t.visible_px) / t.amodal_px : 0.0;
    for (const auto& other : scene.objects) {
      if (other.id == o.id) continue;
      cv::Mat covered = (exact.ids == other.id) & exact.amodal[k];
      if (cv::countNonZero(covered) > 0) t.occluded_by.push_back(other.id);
    }
    t.box = cv::boundingRect(exact.visible[k]);
    t.description = Describe(o);
    truth.push_back(std::move(t));
  }
  return truth;
}

nlohmann::json GroundTruthJson(const SynthScene& scene, const std::vector<ObjectTruth>& truth,
                               const SynthOptions& options, uint64_t seed) {
  const Rigid3 camera_from_world = scene.world_from_camera.Inverse();
  const Eigen::Vector3d up_camera = scene.UpCamera();
  const Eigen::Quaterniond q = scene.world_from_camera.rotation;
  nlohmann::json gt;
  gt["schema"] = kGroundTruthSchema;
  gt["scene"] = scene.name;
  gt["seed"] = seed;
  gt["index"] = scene.index;
  gt["shot"] = ToString(scene.shot);
  gt["pitch_deg"] = scene.pitch_rad * kRadToDeg;
  gt["distance_m"] = scene.distance_m;
  gt["camera_height_m"] = -scene.table_z;
  gt["camera"] = {{"K", ToJson(Eigen::MatrixXd(scene.camera.K()))},
                  {"width", scene.camera.width},
                  {"height", scene.camera.height},
                  {"fov_v_deg", scene.fov_v_rad * kRadToDeg}};
  gt["gravity"] = {{"up_camera", Vec(up_camera)}};
  gt["world_from_camera"] = {{"matrix", ToJson(Eigen::MatrixXd(scene.world_from_camera.Matrix()))},
                             {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                             {"translation", Vec(scene.world_from_camera.translation)}};
  gt["table"] = {{"normal_camera", Vec(up_camera)},
                 {"offset_camera", -scene.table_z},
                 {"normal_world", Vec(Eigen::Vector3d::UnitZ())},
                 {"offset_world", -scene.table_z},
                 {"texture", scene.checker_table ? "checker" : "wood"}};
  gt["background"] = "wall";
  gt["depth"] = {{"file", "depth.png"},
                 {"scale_m", 0.001},
                 {"scale_factor", scene.depth_scale_factor},
                 {"noise_rel", options.depth_noise_rel}};
  gt["masks"] = {{"erode_px", options.mask_erode_px}, {"dilate_px", options.mask_dilate_px}};
  nlohmann::json objects = nlohmann::json::array();
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    const SynthObject& o = scene.objects[k];
    const ObjectTruth& t = truth[k];
    const Rigid3 camera_from_object = camera_from_world * o.world_from_object;
    nlohmann::json j;
    j["id"] = o.id;
    j["name"] = o.name;
    j["shape"] = ToString(o.shape);
    j["color"] = o.color.name;
    j["color_rgb"] = Vec(o.color.rgb.cast<double>());
    j["description"] = t.description;
    j["placement"] = ToString(o.placement);
    j["mesh"] = fmt::format("meshes/obj_{}.ply", o.id);
    j["mesh_extents_m"] = Vec(o.primitive.extents);
    j["center_world"] = Vec(t.center_world);
    j["center_camera"] = Vec(camera_from_world * t.center_world);
    j["world_from_object"] = ToJson(Eigen::MatrixXd(o.world_from_object.Matrix()));
    j["camera_from_object"] = ToJson(Eigen::MatrixXd(camera_from_object.Matrix()));
    j["axes"] = {{"x", Vec(t.axes_world.col(0))}, {"y", Vec(t.axes_world.col(1))}, {"z", Vec(t.axes_world.col(2))}};
    j["size_m"] = Vec(t.size_m);
    j["tilt_from_vertical_deg"] = t.tilt_rad * kRadToDeg;
    j["lean_deg"] = o.lean_rad * kRadToDeg;
    j["volume_m3"] = t.volume_m3;
    j["top_height_m"] = t.top_height_m;
    j["bottom_height_m"] = t.bottom_height_m;
    j["visible_px"] = t.visible_px;
    j["amodal_px"] = t.amodal_px;
    j["visible_fraction"] = t.visible_fraction;
    j["occluded_by"] = t.occluded_by;
    j["box"] = {t.box.x, t.box.y, t.box.width, t.box.height};
    objects.push_back(j);
  }
  gt["objects"] = objects;
  return gt;
}

}  // namespace spatialpin::synth
