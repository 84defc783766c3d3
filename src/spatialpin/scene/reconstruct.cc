#include "spatialpin/models/registry.h"
#include "spatialpin/scene/reconstruct.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/heading.h"
#include "spatialpin/geometry/obb.h"
#include "spatialpin/scene/ablation_inputs.h"
#include "spatialpin/models/backends/reconstructors.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

// Moves the mesh so its bounding-box centre is the object-frame origin: the
// centre the placement puts on the viewing ray.
TriangleMesh Recentred(TriangleMesh mesh) {
  const auto [lo, hi] = mesh.Bounds();
  mesh.Transform(Sim3(1.0, Eigen::Quaterniond::Identity(), -(lo + hi) / 2));
  return mesh;
}

struct ObjectMasks {
  cv::Mat shape;    // occlusion-free
  cv::Mat visible;  // empty when only one mask is known
};

ObjectMasks MasksFor(const Frame& frame, int id) {
  ObjectMasks m;
  const auto amodal = frame.amodal_masks.find(id);
  const auto visible = frame.masks.find(id);
  if (amodal != frame.amodal_masks.end()) {
    m.shape = amodal->second;
    if (visible != frame.masks.end()) m.visible = visible->second;
  } else if (visible != frame.masks.end()) {
    m.shape = visible->second;
  }
  return m;
}

// A body resting on the plane stands upright: z along world up, x and y
// along the smallest rectangle around its footprint.
Eigen::Matrix3d UprightAxes(const TriangleMesh& mesh_world) {
  std::vector<cv::Point2f> footprint;
  for (const auto& v : mesh_world.vertices) footprint.emplace_back(v.x(), v.y());
  if (footprint.size() < 3) return Eigen::Matrix3d::Identity();
  return RotationAboutZ(cv::minAreaRect(footprint).angle * kDeg);
}

void ReconstructObject(const Frame& frame, const Scene& scene, const ReconstructOptions& opt,
                       const Reconstructor& reconstructor, SceneObject& obj) {
  const PinholeCamera& camera = scene.camera;
  const Rigid3& world_from_camera = scene.world_from_camera;
  if (const auto why = frame.mask_errors.find(obj.id); why != frame.mask_errors.end())
    throw Error("no mask: " + why->second);
  const ObjectMasks masks = MasksFor(frame, obj.id);
  if (masks.shape.empty()) throw Error("no mask (masks/obj_<id>.png) for this object");
  const int pixels = cv::countNonZero(masks.shape);
  if (pixels == 0) throw Error("the mask is empty: the object is not in the image");
  if (pixels < opt.min_mask_pixels)
    throw Error(fmt::format("the mask has {} pixels, fewer than the {} needed", pixels, opt.min_mask_pixels));

  if (!opt.object_reconstruction) {
    const cv::Mat& seen = masks.visible.empty() ? masks.shape : masks.visible;
    for (const Eigen::Vector3d& p : BackProjectMask(seen, frame.depth_m, camera))
      obj.mesh_world.vertices.push_back((world_from_camera * p).cast<float>());
    if (obj.mesh_world.vertices.size() < 4) throw Error("fewer than 4 mask pixels have a valid depth");
    obj.mesh_source = "points";
    SetAxesFromMesh(obj, opt.seed);
    obj.ok = true;
    return;
  }

  ObjectObservation obs{camera, masks.shape, masks.visible, frame.depth_m};
  ReconstructionInput in;
  in.object_id = obj.id;
  in.description = obj.description.empty() ? obj.name : obj.description;
  const auto image = opt.object_images.find(obj.id);
  in.bgr = image != opt.object_images.end() ? image->second : frame.rgb;
  in.mask = masks.shape;
  in.visible_mask = masks.visible;
  in.depth_m = frame.depth_m;
  in.camera = camera;
  if (scene.support_plane)
    in.support_plane_camera = Eigen::Vector4d(scene.support_plane->up_camera.x(), scene.support_plane->up_camera.y(),
                                              scene.support_plane->up_camera.z(), scene.support_plane->offset_camera);
  const auto mesh_it = frame.mesh_paths.find(obj.id);
  if (mesh_it != frame.mesh_paths.end()) in.mesh_path = mesh_it->second;
  Reconstruction rec = reconstructor.Reconstruct(in);
  obj.mesh_source = rec.source;

  Sim3 camera_from_object;
  TriangleMesh mesh;
  if (!rec.posed_in_camera) {
    mesh = Recentred(std::move(rec.mesh));
    const TemplatePose pose = EstimateTemplatePose(mesh, masks.shape, camera, opt.templates);
    obj.template_match = pose.match;
    const FitResult fit = FitObject(mesh, pose.hypotheses, 1.0, obs, opt.fit);
    camera_from_object = fit.camera_from_object;
    obj.scale_ratio = fit.scale_ratio;
    obj.scale_iterations = fit.scale_iterations;
    obj.mask_center_px = fit.placement.mask_center_px;
    obj.placement_depth_m = fit.placement.depth_m;
  } else {
    // Depth-lift meshes come posed in the camera frame: no template search,
    // no placement; the scale calibration still grows them over occluded parts.
    const auto [lo, hi] = rec.mesh.Bounds();
    camera_from_object = Sim3(1.0, Eigen::Quaterniond::Identity(), (lo + hi) / 2);
    mesh = Recentred(std::move(rec.mesh));
    const Placement p = RaycastPlacement(obs);
    obj.mask_center_px = p.mask_center_px;
    obj.placement_depth_m = p.depth_m;
    // Calibrating a hull against the very mask it was lifted from only
    // measures the outline's raggedness; with an occlusion-free mask beside
    // the visible one it grows the hull over the hidden parts. The visible
    // part is measured, though, so growing it more than twofold means the
    // occlusion-free mask took in something else (a wall, a neighbour); on
    // the real frames an unbounded growth reached 3.6x. The hull's render
    // already covers the visible mask, so growing it to the whole silhouette
    // scales it by at most sqrt(silhouette area / visible area): an outline
    // made long by thin parts (a bed's posts, a lamp's stem) is no reason to
    // grow further (README "Real RGB-D perception").
    if (!masks.visible.empty() && opt.fit.max_scale_iterations > 0) {
      constexpr double kHullMaxScaleRatio = 2.0;
      FitOptions fit = opt.fit;
      if (fit.max_scale_ratio <= 0) fit.max_scale_ratio = kHullMaxScaleRatio;
      const double area_ratio =
          double(cv::countNonZero(masks.shape | masks.visible)) / std::max(1, cv::countNonZero(masks.visible));
      fit.max_scale_growth = std::clamp(std::sqrt(area_ratio), 1.0, fit.max_scale_ratio);
      const ScaleCalibration cal = CalibrateScale(mesh, camera_from_object, obs, fit);
      obj.scale_ratio = cal.ratio;
      obj.scale_iterations = cal.iterations;
    }
  }
  if (!opt.raycast_placement)
    camera_from_object.translation = BackProjectMaskCentre(masks.visible.empty() ? masks.shape : masks.visible,
                                                           frame.depth_m, camera);
  const Sim3 world_from_object = Sim3(world_from_camera) * camera_from_object;
  obj.mesh_world = mesh.Transformed(world_from_object);
  // Given and reconstructed models have a canonical frame of their own. A
  // depth-lift hull has none, and its minimal box leans with the hull's
  // noise; it is kept upright unless leaning saves a quarter of the volume
  // (a box that really leans). On the SUN RGB-D frames this took sizes in
  // [0.75x, 1.33x] from 60.8 % to 66.7 %.
  const Eigen::Matrix3d canonical =
      rec.posed_in_camera ? UprightAxes(obj.mesh_world) : world_from_object.rotation.toRotationMatrix();
  SetAxesFromMesh(obj, opt.seed, canonical);
  obj.ok = true;
}

void CheckFrameUsable(const Frame& frame) {
  const std::string where = frame.dir.string();
  if (!frame.camera)
    throw Error(fmt::format("{}: no camera intrinsics: add camera.json (K or fov_v_deg) or use --intrinsics", where));
  if (frame.depth_m.empty())
    throw Error(fmt::format("{}: no metric depth: add depth.png with camera.json's depth_scale_m, or use --depth onnx:MODEL|kserve:URL", where));
}

}  // namespace

void SetAxesFromMesh(SceneObject& obj, std::uint64_t seed, const std::optional<Eigen::Matrix3d>& world_from_mesh,
                     double slack) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(obj.mesh_world.vertices.size());
  for (const auto& v : obj.mesh_world.vertices) points.push_back(v.cast<double>());
  OrientedBox box = MinimalObb(points, static_cast<unsigned>(seed));
  if (world_from_mesh) {
    const OrientedBox canonical = FitBoxWithAxes(points, *world_from_mesh);
    if (canonical.Volume() <= slack * box.Volume()) box = canonical;
  }
  const ObjectAxes axes = AssignObjectAxes(box);
  obj.world_from_object = axes.WorldFromObject();
  obj.size_m = axes.size;
  obj.tilt_rad = TiltFromVertical(axes.rotation);
}

CoarseScene EstimateFrameCoarseScene(const Frame& frame, const ReconstructOptions& opt) {
  CheckFrameUsable(frame);
  cv::Mat objects_mask = cv::Mat::zeros(frame.rgb.size(), CV_8U);
  for (const auto& [id, m] : frame.masks) objects_mask |= m;
  for (const auto& [id, m] : frame.amodal_masks) objects_mask |= m;
  return EstimateCoarseScene(frame.depth_m, *frame.camera, objects_mask, opt.coarse, opt.seed);
}

Scene ReconstructScene(const Frame& frame, const ReconstructOptions& opt) {
  return ReconstructScene(frame, EstimateFrameCoarseScene(frame, opt), opt);
}

Scene ReconstructScene(const Frame& frame, const CoarseScene& cs, const ReconstructOptions& opt) {
  CheckFrameUsable(frame);
  const std::string where = frame.dir.string();
  Scene scene;
  scene.frame_dir = where;
  scene.camera = *frame.camera;
  scene.world_from_camera = cs.world_from_camera;
  scene.frame_source = cs.frame_source;
  scene.support_plane = cs.support_plane;
  scene.scene_min_m = cs.scene_min_m;
  scene.scene_max_m = cs.scene_max_m;

  std::unique_ptr<Reconstructor> default_reconstructor;
  const Reconstructor* reconstructor = opt.reconstructor;
  if (!reconstructor) {
    default_reconstructor = MakeReconstructor(opt.use_given_meshes ? "auto" : "depth-lift", opt.lift);
    reconstructor = default_reconstructor.get();
  }
  for (const FrameObject& fo : frame.objects) {
    SceneObject obj;
    obj.id = fo.id;
    obj.name = fo.name;
    obj.description = fo.description;
    try {
      ReconstructObject(frame, scene, opt, *reconstructor, obj);
    } catch (const Error& e) {
      obj.ok = false;
      obj.failure_reason = e.what();
      obj.mesh_world = {};
    }
    scene.objects.push_back(std::move(obj));
  }
  return scene;
}

}  // namespace spatialpin
