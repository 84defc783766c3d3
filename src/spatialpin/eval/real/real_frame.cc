#include "spatialpin/eval/real/real_frame.h"

#include <cmath>
#include <numbers>

#include "spatialpin/geometry/obb.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/json_file.h"

namespace spatialpin::real {

namespace fs = std::filesystem;

nlohmann::json GroundTruthJson(const ImportedFrame& f) {
  nlohmann::json gt;
  gt["schema"] = "spatialpin-real-gt/1";
  gt["scene"] = f.name;
  gt["source"] = f.source;
  gt["notes"] = f.notes;
  if (f.frame.camera)
    gt["camera"] = {{"K", ToJson(Eigen::MatrixXd(f.frame.camera->K()))},
                    {"width", f.frame.camera->width},
                    {"height", f.frame.camera->height}};
  std::optional<Rigid3> world_from_camera;
  if (f.up_camera) {
    gt["gravity"] = {{"up_camera", ToJson(Eigen::Vector3d(*f.up_camera))}, {"source", f.up_source}};
    world_from_camera = WorldFromCameraForUp(*f.up_camera);
    gt["world_from_camera"] = {{"matrix", ToJson(Eigen::MatrixXd(world_from_camera->Matrix()))}};
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const GtBox& b : f.boxes) {
    nlohmann::json o = {{"id", b.id},
                        {"name", b.name},
                        {"shape", "box"},
                        {"confidence", b.confidence},
                        {"center_camera", ToJson(b.camera_from_box.translation)},
                        {"camera_from_object", ToJson(Eigen::MatrixXd(b.camera_from_box.Matrix()))},
                        {"size_m", ToJson(b.size_m)}};
    if (!b.note.empty()) o["note"] = b.note;
    if (world_from_camera) {
      // DESIGN.md's axis rule in the gravity frame, as the synth truth has it.
      const OrientedBox box{b.camera_from_box.translation, b.camera_from_box.RotationMatrix(), b.size_m};
      const ObjectAxes axes = AssignObjectAxes(box, *world_from_camera);
      o["axes"] = {{"x", ToJson(Eigen::Vector3d(axes.rotation.col(0)))},
                   {"y", ToJson(Eigen::Vector3d(axes.rotation.col(1)))},
                   {"z", ToJson(Eigen::Vector3d(axes.rotation.col(2)))}};
      o["size_world_axes_m"] = ToJson(axes.size);
      o["tilt_from_vertical_deg"] = TiltFromVertical(axes.rotation) * 180.0 / std::numbers::pi;
    }
    objects.push_back(o);
  }
  gt["objects"] = objects;
  return gt;
}

void WriteImportedFrames(const std::vector<ImportedFrame>& frames, const fs::path& out_dir) {
  for (const ImportedFrame& f : frames) {
    const fs::path dir = out_dir / f.name;
    WriteFrame(f.frame, dir, f.depth_scale_m);
    WriteJsonFileAtomic(dir / "gt.json", GroundTruthJson(f));
  }
}

}  // namespace spatialpin::real
