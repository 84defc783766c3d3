#include "spatialpin/plan/plan_outputs.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/glb_writer.h"
#include "spatialpin/models/backends/opencv_inpainter.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

const SceneObject& Moving(const Scene& scene, const Trajectory& trajectory) {
  const SceneObject* o = scene.Find(trajectory.object);
  if (!o) throw Error(fmt::format("plan: the trajectory's object {} is not in the scene", trajectory.object));
  if (o->mesh_world.empty()) throw Error(fmt::format("plan: object {} ({}) has no mesh to show", o->id, o->name));
  return *o;
}

// The moving object's mesh in its own frame (the scene stores it placed).
TriangleMesh ObjectFrameMesh(const SceneObject& o) { return o.mesh_world.Transformed(Sim3(o.world_from_object.Inverse())); }

}  // namespace

cv::Mat FrameObjectMask(const SceneFolder& folder, int id) {
  const fs::path path = folder.frame / "masks" / fmt::format("obj_{}.png", id);
  if (folder.frame.empty() || folder.rgb.empty() || !fs::exists(path)) return cv::Mat();
  return ReadMask(path, folder.rgb.size());
}

cv::Mat InpaintMovingObject(const Scene& scene, const cv::Mat& rgb, int object_id, const cv::Mat& mask) {
  if (rgb.empty()) return cv::Mat();
  cv::Mat hole;
  if (!mask.empty()) {
    if (mask.size() != rgb.size()) throw Error("plan: the moving object's mask is not the size of the input image");
    hole = mask != 0;
  } else {
    const SceneObject* o = scene.Find(object_id);
    if (!o || o->mesh_world.empty()) throw Error(fmt::format("plan: object {} has no mesh to find its pixels", object_id));
    RenderLayers layers;
    layers.mask = false;
    layers.ids = true;
    std::vector<RenderItem> items;
    for (const SceneObject& other : scene.objects)  // the others, so that only its visible pixels are filled
      if (other.ok && !other.mesh_world.empty())
        items.push_back({&other.mesh_world, Sim3(scene.world_from_camera.Inverse()), other.id});
    hole = Render(items, scene.camera, layers).ids == object_id;
    if (hole.size() != rgb.size()) cv::resize(hole, hole, rgb.size(), 0, 0, cv::INTER_NEAREST);
  }
  // A few pixels more: the silhouette's and the mask's edges blend into the background.
  cv::dilate(hole, hole, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  return OpenCvInpainter(OpenCvInpainter::Method::kTelea).Inpaint(rgb, hole);
}

void WriteTrajectoryGlb(const Scene& scene, const Trajectory& trajectory, const fs::path& path) {
  const SceneObject& moving = Moving(scene, trajectory);
  const Sim3 gltf_from_world = GltfFromWorld();
  GlbScene glb;
  int node = -1;
  for (const SceneObject& o : scene.objects) {
    if (!o.ok || o.mesh_world.empty()) continue;
    const std::string name = fmt::format("obj_{}_{}", o.id, o.name);
    if (o.id == moving.id)
      node = glb.Add(name, ObjectFrameMesh(o), gltf_from_world * Sim3(o.world_from_object));
    else
      glb.Add(name, o.mesh_world, gltf_from_world);
  }
  GlbScene::Animation a;
  a.name = fmt::format("move_obj_{}", moving.id);
  a.node = node;
  for (const TimedPose& s : trajectory.samples) {
    if (!a.times_s.empty() && s.t_s <= a.times_s.back()) continue;  // a zero-length trajectory keeps one key
    const Sim3 pose = gltf_from_world * Sim3(s.world_from_object);
    a.times_s.push_back(s.t_s);
    a.translations.push_back(pose.translation);
    a.rotations.push_back(pose.rotation);
  }
  // Consecutive keys in one hemisphere so that component-wise interpolation takes the short way.
  for (size_t i = 1; i < a.rotations.size(); ++i)
    if (a.rotations[i].dot(a.rotations[i - 1]) < 0) a.rotations[i].coeffs() *= -1;
  glb.animations.push_back(a);
  WriteGlb(path, glb);
}

cv::Mat RenderTrajectoryFrame(const Scene& scene, const cv::Mat& background, const Trajectory& trajectory,
                              size_t index) {
  const SceneObject& moving = Moving(scene, trajectory);
  if (index >= trajectory.samples.size()) throw Error("plan: frame index beyond the trajectory");
  const PinholeCamera& camera = scene.camera;
  const Rigid3 camera_from_world = scene.world_from_camera.Inverse();
  const TriangleMesh local = ObjectFrameMesh(moving);
  std::vector<RenderItem> items;
  for (const SceneObject& o : scene.objects) {
    if (!o.ok || o.mesh_world.empty() || o.id == moving.id) continue;
    items.push_back({&o.mesh_world, Sim3(camera_from_world), o.id});
  }
  RenderItem item{&local, Sim3(camera_from_world * trajectory.samples[index].world_from_object), moving.id,
                  Eigen::Vector3f(0.9f, 0.6f, 0.2f)};
  items.push_back(item);
  RenderLayers layers;
  layers.ids = layers.color = true;
  const RenderResult r = Render(items, camera, layers);
  cv::Mat frame = background.empty() ? cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(40, 40, 40))
                                     : background.clone();
  if (frame.size() != r.color.size()) cv::resize(frame, frame, r.color.size());
  const cv::Mat mine = r.ids == moving.id;
  r.color.copyTo(frame, mine);
  return frame;
}

fs::path WriteTrajectoryVideo(const Scene& scene, const cv::Mat& rgb, const Trajectory& trajectory,
                              const fs::path& mp4_path, const cv::Mat& mask) {
  const cv::Mat background = InpaintMovingObject(scene, rgb, trajectory.object, mask);
  const double fps = trajectory.sample_rate_hz > 0 ? trajectory.sample_rate_hz : 30.0;
  const cv::Size size(scene.camera.width, scene.camera.height);
  cv::VideoWriter writer(mp4_path.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size);
  if (writer.isOpened()) {
    for (size_t i = 0; i < trajectory.samples.size(); ++i)
      writer.write(RenderTrajectoryFrame(scene, background, trajectory, i));
    writer.release();
    if (fs::exists(mp4_path) && fs::file_size(mp4_path) > 0) return mp4_path;
  }
  const fs::path frames = mp4_path.parent_path() / (mp4_path.stem().string() + "_frames");
  fs::create_directories(frames);
  for (size_t i = 0; i < trajectory.samples.size(); ++i)
    WriteRgb(frames / fmt::format("frame_{:05d}.png", i), RenderTrajectoryFrame(scene, background, trajectory, i));
  return frames;
}

fs::path WriteTrajectoryOutputs(const SceneFolder& folder, const Trajectory& trajectory, const fs::path& out_dir,
                                bool video) {
  fs::create_directories(out_dir);
  WriteJsonFileAtomic(out_dir / "trajectory.json", TrajectoryToJson(trajectory));
  WriteTrajectoryGlb(folder.scene, trajectory, out_dir / "animation.glb");
  return video ? WriteTrajectoryVideo(folder.scene, folder.rgb, trajectory, out_dir / "video.mp4",
                                      FrameObjectMask(folder, trajectory.object))
               : fs::path();
}

}  // namespace spatialpin
