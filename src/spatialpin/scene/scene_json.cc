#include "spatialpin/scene/scene_json.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "spatialpin/geometry/rigid3_json.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {

namespace {


nlohmann::json RigidToJson(const Rigid3& t) {
  const Eigen::Quaterniond& q = t.rotation;
  return {{"matrix", ToJson(Eigen::MatrixXd(t.Matrix()))},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"translation_m", ToJson(t.translation)}};
}

nlohmann::json ObjectToJson(const SceneObject& o) {
  const TemplateMatch& tm = o.template_match;
  return {
      {"id", o.id},
      {"name", o.name},
      {"description", o.description},
      {"status", o.ok ? "ok" : "failed"},
      {"reason", o.failure_reason},
      {"center_m", ToJson(o.Center())},
      {"world_from_object", ToJson(Eigen::MatrixXd(o.world_from_object.Matrix()))},
      {"axes", {{"x", ToJson(Eigen::Vector3d(o.Axis(0)))}, {"y", ToJson(Eigen::Vector3d(o.Axis(1)))},
                {"z", ToJson(Eigen::Vector3d(o.Axis(2)))}}},
      {"size_m", ToJson(o.size_m)},
      {"tilt_rad", o.tilt_rad},
      {"tilt_deg", o.tilt_rad * kRadToDeg},
      {"mesh", {{"source", o.mesh_source}, {"path", o.mesh_path}}},
      {"template_match",
       {{"used", tm.used},
        {"view_index", tm.view_index},
        {"view_direction", ToJson(tm.view_direction)},
        {"inplane_rad", tm.inplane_rad},
        {"inplane_deg", tm.inplane_rad * kRadToDeg},
        {"score", tm.score},
        {"views_scored", tm.views_scored}}},
      {"scale", {{"ratio", o.scale_ratio}, {"iterations", o.scale_iterations}}},
      {"mask_center_px", ToJson(o.mask_center_px)},
      {"placement_depth_m", o.placement_depth_m},
  };
}

SceneObject ObjectFromJson(const JsonAt& j) {
  SceneObject o;
  o.id = j["id"].Int();
  o.name = j["name"].String();
  if (auto d = j.Find("description")) o.description = d->String();
  const std::string status = j["status"].String();
  if (status != "ok" && status != "failed") j["status"].Fail(fmt::format("must be \"ok\" or \"failed\", not \"{}\"", status));
  o.ok = status == "ok";
  if (auto r = j.Find("reason")) o.failure_reason = r->String();
  if (!o.ok && o.failure_reason.empty()) j.Fail("is a failed object without a \"reason\"");

  // Everything below describes a reconstruction: required for ok objects,
  // optional for failed ones (which may have stopped at any stage).
  auto field = [&](const char* key) -> std::optional<JsonAt> {
    if (o.ok) return j[key];
    return j.Find(key);
  };
  if (auto m = field("world_from_object")) o.world_from_object = RigidFromJson(*m);
  if (auto s = field("size_m")) {
    o.size_m = s->Vec3();
    if (o.ok && (o.size_m.array() < 0).any()) s->Fail("must not be negative");
  }
  if (auto t = field("tilt_rad")) o.tilt_rad = t->Number();
  if (auto mesh = field("mesh")) {
    o.mesh_source = (*mesh)["source"].String();
    o.mesh_path = (*mesh)["path"].String();
  }
  if (auto tm = field("template_match")) {
    TemplateMatch& m = o.template_match;
    m.used = (*tm)["used"].Bool();
    m.view_index = (*tm)["view_index"].Int();
    m.view_direction = (*tm)["view_direction"].Vec3();
    m.inplane_rad = (*tm)["inplane_rad"].Number();
    m.score = (*tm)["score"].Number();
    m.views_scored = (*tm)["views_scored"].Int();
  }
  if (auto sc = field("scale")) {
    o.scale_ratio = (*sc)["ratio"].Number();
    o.scale_iterations = (*sc)["iterations"].Int();
  }
  if (auto mc = field("mask_center_px")) o.mask_center_px = mc->Vec2();
  if (auto pd = field("placement_depth_m")) o.placement_depth_m = pd->Number();
  return o;
}

}  // namespace

nlohmann::json SceneToJson(const Scene& scene) {
  nlohmann::json j;
  j["schema"] = kSceneSchema;
  j["frame_dir"] = scene.frame_dir;
  j["camera"] = {{"K", ToJson(Eigen::MatrixXd(scene.camera.K()))},
                 {"width", scene.camera.width},
                 {"height", scene.camera.height},
                 {"fov_v_deg", scene.camera.fy > 0 ? scene.camera.VerticalFov() * kRadToDeg : 0.0}};
  j["world_from_camera"] = RigidToJson(scene.world_from_camera);
  j["frame_source"] = scene.frame_source;
  if (scene.support_plane) {
    const SupportPlane& p = *scene.support_plane;
    j["support_plane"] = {{"up_camera", ToJson(p.up_camera)},
                          {"offset_camera_m", p.offset_camera},
                          {"height_world_m", p.height_world},
                          {"inliers", p.inliers}};
  } else {
    j["support_plane"] = nullptr;
  }
  j["scene_size_m"] = {{"size", ToJson(Eigen::Vector3d(scene.SceneSize()))},
                       {"min", ToJson(scene.scene_min_m)},
                       {"max", ToJson(scene.scene_max_m)}};
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : scene.objects) objects.push_back(ObjectToJson(o));
  j["objects"] = std::move(objects);
  return j;
}

Scene SceneFromJson(const nlohmann::json& doc, const std::string& what) {
  const JsonAt j(doc, what);
  if (!doc.is_object()) j.Fail("is not a scene (expected a JSON object)");
  const std::string schema = j["schema"].String();
  if (schema != kSceneSchema)
    j["schema"].Fail(fmt::format("is \"{}\"; this reader understands \"{}\"", schema, kSceneSchema));

  Scene s;
  if (auto fd = j.Find("frame_dir")) s.frame_dir = fd->String();
  const JsonAt cam = j["camera"];
  s.camera = PinholeCamera::FromK(cam["K"].Matrix(3, 3), cam["width"].Int(), cam["height"].Int());
  s.camera.Validate(what + ": field 'camera'");
  s.world_from_camera = RigidFromJson(j["world_from_camera"]["matrix"]);
  s.frame_source = j["frame_source"].String();
  if (auto sp = j.Find("support_plane")) {
    SupportPlane p;
    p.up_camera = (*sp)["up_camera"].Vec3();
    p.offset_camera = (*sp)["offset_camera_m"].Number();
    p.height_world = (*sp)["height_world_m"].Number();
    p.inliers = (*sp)["inliers"].Int();
    s.support_plane = p;
  }
  const JsonAt size = j["scene_size_m"];
  s.scene_min_m = size["min"].Vec3();
  s.scene_max_m = size["max"].Vec3();

  const JsonAt objects = j["objects"];
  std::set<int> ids;
  for (std::size_t i = 0; i < objects.ArraySize(); ++i) {
    SceneObject o = ObjectFromJson(objects[i]);
    if (!ids.insert(o.id).second) objects[i]["id"].Fail(fmt::format("repeats object id {}", o.id));
    s.objects.push_back(std::move(o));
  }
  return s;
}

void WriteSceneJson(const Scene& scene, const std::filesystem::path& path) {
  WriteJsonFileAtomic(path, SceneToJson(scene));
}

Scene ReadSceneJson(const std::filesystem::path& path) { return SceneFromJson(ReadJsonFile(path), path.string()); }

}  // namespace spatialpin
