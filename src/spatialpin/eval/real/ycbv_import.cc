#include "spatialpin/eval/real/ycbv_import.h"

#include <fmt/format.h>

#include "spatialpin/geometry/plane_fit.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::real {

namespace fs = std::filesystem;

namespace {

const fs::path& Require(const fs::path& p) {
  if (!fs::exists(p)) throw Error(fmt::format("{}: missing (expected the YCB-V sample layout, see its README.txt)", p.string()));
  return p;
}

const JsonAt FindObject(const JsonAt& objects, int obj_id) {
  for (std::size_t i = 0; i < objects.ArraySize(); ++i)
    if (objects[i]["obj_id"].Int() == obj_id) return objects[i];
  objects.Fail(fmt::format("has no object with obj_id {}", obj_id));
}

// Up = the normal, toward the camera, of the dominant plane among the depth
// pixels outside the object masks.
Eigen::Vector3d TableUp(const Frame& f) {
  cv::Mat objects = cv::Mat::zeros(f.rgb.size(), CV_8U);
  for (const auto& [id, m] : f.amodal_masks) objects |= m;
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < f.depth_m.rows; v += 2)
    for (int u = 0; u < f.depth_m.cols; u += 2) {
      const float z = f.depth_m.at<float>(v, u);
      if (z > 0 && !objects.at<uchar>(v, u)) points.push_back(f.camera->BackProject({u, v}, z));
    }
  PlaneFitOptions opt;
  opt.threshold_m = 0.005;
  opt.orient_toward = Eigen::Vector3d::Zero();
  return FitPlaneRansac(points, opt).plane.normal;
}

}  // namespace

std::vector<ImportedFrame> ImportYcbv(const fs::path& src) {
  const fs::path gt_path = Require(src / "derived" / "objects_gt.json");
  const nlohmann::json doc = ReadJsonFile(gt_path);
  const JsonAt j(doc, gt_path.string());

  ImportedFrame f;
  f.name = "ycbv_000629";
  f.source = "YCB-Video (BOP ycbv) test scene 50, image 629: " + src.string();
  f.frame.rgb = ReadRgb(Require(src / "rgb" / "000629.png"));
  const cv::Size size = f.frame.rgb.size();
  f.frame.camera = PinholeCamera::FromK(j["K"].Matrix(3, 3), size.width, size.height);
  f.frame.camera->Validate(gt_path.string() + ": K");
  f.depth_scale_m = j["depth_scale_to_mm"].Number() * 1e-3;
  f.frame.depth_m = ReadDepthPng16(Require(src / "depth" / "000629.png"), f.depth_scale_m, size);

  const JsonAt objects = j["objects"];
  // Cracker box: exact pose of the BOP model; the box is the model's bounding box.
  {
    const fs::path mesh = Require(src / "models" / "ycbv_obj_000002_cracker_box_bop.ply");
    const JsonAt o = FindObject(objects, 2);
    const Rigid3 camera_from_model(Eigen::Matrix3d(o["R_model_to_cam"].Matrix(3, 3)), o["t_model_to_cam_m"].Vec3());
    const auto [lo, hi] = ReadMesh(mesh, MeshUnits::kAuto).Bounds();
    const Eigen::Vector3d centre_model = 0.5 * (lo + hi);
    f.boxes.push_back({2, "cracker box",
                       Rigid3(camera_from_model.rotation, camera_from_model * centre_model),
                       hi - lo, "exact", "BOP ycbv obj 2 pose; box = the model's bounding box"});
    f.frame.objects.push_back({2, "cracker box", "a red cracker box (Cheez-It)", std::nullopt});
    f.frame.masks[2] = ReadMask(Require(src / "derived" / "mask_obj000002_visib.png"), size);
    f.frame.amodal_masks[2] = ReadMask(Require(src / "derived" / "mask_obj000002_amodal.png"), size);
    f.frame.mesh_paths[2] = mesh;
  }
  // Mustard bottle: box derived by ICP of a non-dataset mesh (README.txt).
  {
    const JsonAt o = FindObject(objects, 5);
    f.boxes.push_back({5, "mustard bottle",
                       Rigid3(Eigen::Matrix3d(o["bbox3d_R_box_to_cam"].Matrix(3, 3)), o["bbox3d_center_cam_m"].Vec3()),
                       o["bbox3d_size_m_box_axes"].Vec3(), "derived",
                       "box of the eleramp mesh aligned by ICP (median residual 2.5 mm); not for strict thresholds"});
    f.frame.objects.push_back({5, "mustard bottle", "a yellow mustard bottle", std::nullopt});
    f.frame.masks[5] = ReadMask(Require(src / "derived" / "mask_obj000005_visib.png"), size);
    f.frame.amodal_masks[5] = ReadMask(Require(src / "derived" / "mask_obj000005_amodal.png"), size);
    f.frame.mesh_paths[5] = Require(src / "models" / "eleramp_YcbMustardBottle_textured_simple_reoriented.obj");
  }
  f.up_camera = TableUp(f.frame);
  f.up_source = "derived: RANSAC plane (5 mm band) fitted to the depth outside the object masks (the table)";
  f.notes = {"power drill (ycbv obj 15) left out: no mask and only a model-origin position",
             "banana and tomato soup can are in view but have no ground truth",
             "masks are renders of the GT poses (visible = |render - depth| < 10 mm), i.e. oracle segmentation"};
  return {f};
}

}  // namespace spatialpin::real
