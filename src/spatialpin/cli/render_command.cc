// `spatialpin render`: draws a frame folder's objects under a pose (a
// reconstruction's scene.json or the synth ground truth's gt.json) over the
// frame's image, and scores each silhouette against the frame's mask: a quick
// visual and numeric pose check.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/cli/commands.h"
#include "spatialpin/eval/scene_eval/scene_eval.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string frame, scene, gt, out, layer = "overlay";
  double alpha = 0.5;
  bool json = false;
};

// One object to draw: its mesh in the frame it is posed from.
struct PosedObject {
  int id = 0;
  std::string name;
  std::string status = "ok";  // "failed" objects of a scene.json are listed but not drawn
  TriangleMesh mesh;
  Sim3 camera_from_mesh;
};

struct PosedScene {
  PinholeCamera camera;
  std::vector<PosedObject> objects;
};

// A scene folder (or its scene.json): each ok object's placed world-frame
// mesh, seen through camera_from_world.
PosedScene FromSceneFolder(const fs::path& path) {
  if (!fs::is_directory(path)) {
    if (!fs::exists(path)) throw Error(fmt::format("{}: file does not exist", path.string()));
    if (path.filename() != "scene.json")
      throw Error(fmt::format("{}: expected a scene folder or its scene.json", path.string()));
  }
  const Scene scene = LoadSceneFolder(fs::is_directory(path) ? path : path.parent_path()).scene;
  const Sim3 camera_from_world(scene.world_from_camera.Inverse());
  PosedScene posed{scene.camera, {}};
  for (const SceneObject& o : scene.objects) {
    PosedObject p{o.id, o.name};
    if (o.ok) {
      p.mesh = o.mesh_world;
      p.camera_from_mesh = camera_from_world;
    } else {
      p.status = "failed";
    }
    posed.objects.push_back(std::move(p));
  }
  return posed;
}

// gt.json: the frame's object-frame meshes under each object's
// camera_from_object (for the synth ground truth the mesh origin is the
// object's centre, so the reader's centre and rotation are that pose).
PosedScene FromGroundTruth(const fs::path& path, const Frame& frame) {
  const GtScene gt = ReadGroundTruth(path);
  if (!frame.camera)
    throw Error(fmt::format("{}: no camera.json; --gt needs the frame's camera", frame.dir.string()));
  PosedScene posed{*frame.camera, {}};
  for (const GtObject& g : gt.objects) {
    if (!g.camera_from_object_rotation)
      throw Error(fmt::format("{}: object {} has no rotation (camera_from_object)", path.string(), g.id));
    const auto mesh = frame.mesh_paths.find(g.id);
    if (mesh == frame.mesh_paths.end())
      throw Error(fmt::format("{}: no meshes/obj_{}.ply (or .obj, .glb) for object {} of {}", frame.dir.string(),
                              g.id, g.id, path.string()));
    PosedObject p{g.id, g.name};
    p.mesh = ReadMesh(mesh->second, MeshUnits::kAuto);
    p.camera_from_mesh = Sim3(Rigid3(*g.camera_from_object_rotation, g.center_camera));
    posed.objects.push_back(std::move(p));
  }
  return posed;
}

// A distinct, bright BGR colour per id (golden-ratio hue steps).
cv::Vec3b IdColor(int id) {
  const double hue = std::fmod(0.1 + 0.618033988749895 * id, 1.0);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(hue * 180.0), 210, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Mat ColorIds(const cv::Mat& ids) {
  cv::Mat out(ids.size(), CV_8UC3, cv::Scalar::all(0));
  for (int r = 0; r < ids.rows; ++r)
    for (int c = 0; c < ids.cols; ++c)
      if (const int id = ids.at<int>(r, c); id >= 0) out.at<cv::Vec3b>(r, c) = IdColor(id);
  return out;
}

// The rgb blended with the shaded render where it covers, then each object's
// visible silhouette outlined in its id colour.
cv::Mat Overlay(const cv::Mat& rgb, const RenderResult& render, const std::vector<PosedObject>& objects,
                double alpha) {
  cv::Mat blended;
  cv::addWeighted(rgb, 1.0 - alpha, render.color, alpha, 0.0, blended);
  cv::Mat out = rgb.clone();
  blended.copyTo(out, render.mask);
  const int thickness = std::max(1, std::min(rgb.cols, rgb.rows) / 240);
  for (const PosedObject& o : objects) {
    if (o.status != "ok") continue;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(render.ids == o.id, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const cv::Vec3b c = IdColor(o.id);
    cv::drawContours(out, contours, -1, cv::Scalar(c[0], c[1], c[2]), thickness, cv::LINE_AA);
  }
  return out;
}

double Iou(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
}

// Against the amodal mask the object's silhouette alone is compared, against
// the visible mask its unoccluded part of the full render.
nlohmann::json ScoreObject(const PosedObject& o, const Frame& frame, const RenderResult& render,
                           const PinholeCamera& camera) {
  nlohmann::json j = {{"id", o.id}, {"name", o.name}, {"status", o.status}};
  if (o.status != "ok") return j;
  cv::Mat rendered, truth;
  if (const auto a = frame.amodal_masks.find(o.id); a != frame.amodal_masks.end()) {
    RenderMask(o.mesh, o.camera_from_mesh, camera, rendered);
    truth = a->second;
    j["mask"] = "amodal";
  } else if (const auto v = frame.masks.find(o.id); v != frame.masks.end()) {
    rendered = render.ids == o.id;
    truth = v->second;
    j["mask"] = "visible";
  } else {
    rendered = render.ids == o.id;
    j["mask"] = nullptr;
    j["iou"] = nullptr;
    j["rendered_px"] = cv::countNonZero(rendered);
    return j;
  }
  j["iou"] = Iou(rendered, truth);
  j["rendered_px"] = cv::countNonZero(rendered);
  j["mask_px"] = cv::countNonZero(truth);
  return j;
}

void WriteLayer(const fs::path& out, const std::string& layer, const cv::Mat& rgb, const RenderResult& render,
                const std::vector<PosedObject>& objects, double alpha) {
  if (layer == "overlay") {
    WriteRgb(out, Overlay(rgb, render, objects, alpha));
  } else if (layer == "mask") {
    WriteMask(out, render.mask);
  } else if (layer == "depth") {
    WriteDepthPng16(out, render.depth, 0.001);
  } else if (layer == "ids") {
    WriteRgb(out, ColorIds(render.ids));
  } else {
    WriteRgb(out, render.color);
  }
}

void CheckOutputPath(const fs::path& out, const fs::path& frame_dir) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png") throw Error(fmt::format("{}: the output must be a .png file", out.string()));
  std::error_code ec;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (fs::equivalent(parent, frame_dir, ec))
    throw Error(fmt::format("{}: would write into the input frame folder; choose another -o", out.string()));
  if (!fs::is_directory(parent)) throw Error(fmt::format("{}: no such folder for the output", parent.string()));
}

void RunRender(const RenderArgs& a) {
  const Frame frame = LoadFrame(a.frame);
  CheckOutputPath(a.out, frame.dir);
  PosedScene posed = a.scene.empty() ? FromGroundTruth(a.gt, frame) : FromSceneFolder(a.scene);
  // Overlaid in its id colour, a render stands apart from the image it
  // covers; in the object's own colours a misplacement would hardly show.
  if (a.layer == "overlay")
    for (PosedObject& o : posed.objects) o.mesh.vertex_colors.clear();
  const std::string pose_file = a.scene.empty() ? a.gt : a.scene;
  if (posed.camera.width != frame.rgb.cols || posed.camera.height != frame.rgb.rows)
    throw Error(fmt::format("{}: camera is {}x{} but {}'s image is {}x{}", pose_file, posed.camera.width,
                            posed.camera.height, frame.dir.string(), frame.rgb.cols, frame.rgb.rows));

  std::vector<RenderItem> items;
  for (const PosedObject& o : posed.objects) {
    if (o.status != "ok") continue;
    const cv::Vec3b c = IdColor(o.id);
    items.push_back({&o.mesh, o.camera_from_mesh, o.id, Eigen::Vector3f(c[2], c[1], c[0]) / 255.0f});
  }
  RenderLayers layers;
  layers.depth = layers.ids = layers.color = true;
  const RenderResult render = Render(items, posed.camera, layers);
  WriteLayer(a.out, a.layer, frame.rgb, render, posed.objects, a.alpha);

  nlohmann::json objects = nlohmann::json::array();
  for (const PosedObject& o : posed.objects) objects.push_back(ScoreObject(o, frame, render, posed.camera));
  if (a.json) {
    const nlohmann::json doc = {{"frame", frame.dir.string()},
                                {"pose", pose_file},
                                {"source", a.scene.empty() ? "gt" : "scene"},
                                {"layer", a.layer},
                                {"output", a.out},
                                {"objects", objects}};
    std::printf("%s\n", doc.dump(2).c_str());
    return;
  }
  for (const auto& o : objects) {
    if (o["status"] != "ok") {
      std::printf("  object %d (%s): %s, not drawn\n", o["id"].get<int>(), o["name"].get<std::string>().c_str(),
                  o["status"].get<std::string>().c_str());
    } else if (o["iou"].is_null()) {
      std::printf("  object %d (%s): no mask to compare\n", o["id"].get<int>(), o["name"].get<std::string>().c_str());
    } else {
      std::printf("  object %d (%s): IoU %.3f against its %s mask\n", o["id"].get<int>(),
                  o["name"].get<std::string>().c_str(), o["iou"].get<double>(),
                  o["mask"].get<std::string>().c_str());
    }
  }
  std::printf("wrote %s (%s)\n", a.out.c_str(), a.layer.c_str());
}

}  // namespace

void RegisterRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a frame folder's meshes under a scene.json or gt.json pose to check it: an overlay on the "
                "image (or a raw layer) and each object's mask IoU");
  cmd->add_option("frame", a->frame, "Frame folder (rgb, camera.json, masks/, masks_amodal/, meshes/)")->required();
  CLI::Option_group* pose = cmd->add_option_group("pose", "Where the poses come from (exactly one)");
  pose->add_option("--scene", a->scene, "A reconstruction: its scene folder or the folder's scene.json");
  pose->add_option("--gt", a->gt, "Ground truth gt.json (poses the frame's meshes/obj_<id>.ply)");
  pose->require_option(1);
  cmd->add_option("-o,--out", a->out, "Output PNG")->required();
  cmd->add_option("--layer", a->layer,
                  "overlay: image + shaded render + outlines; mask; depth (16-bit, mm); ids (colour per id); color")
      ->check(CLI::IsMember({"overlay", "mask", "depth", "ids", "color"}))
      ->capture_default_str();
  cmd->add_option("--alpha", a->alpha, "Weight of the render in the overlay")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the per-object mask IoU as JSON");
  cmd->callback([a] { RunRender(*a); });
}

}  // namespace spatialpin::cli
