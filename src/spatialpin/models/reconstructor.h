#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// What a reconstructor may look at for one object.
struct ReconstructionInput {
  int object_id = 0;
  std::string description;
  cv::Mat bgr;           // CV_8UC3; with the two-step segmentation, the other objects inpainted away
  cv::Mat mask;          // CV_8U 0/255 occlusion-free mask
  cv::Mat visible_mask;  // CV_8U 0/255 visible part; empty when only one mask is known
  cv::Mat depth_m;       // CV_32F metres, 0 = invalid
  PinholeCamera camera;
  // The support plane in camera coordinates (unit normal toward the camera, offset).
  std::optional<Eigen::Vector4d> support_plane_camera;
  std::filesystem::path mesh_path;  // the frame's meshes/obj_<id>.*; empty when none
};

struct Reconstruction {
  TriangleMesh mesh;
  // True: the mesh is metric and in the camera frame (depth-lift), so it needs
  // no pose search. False: it is in a frame and scale of its own (a given
  // model, an image-to-3D service); the template pose search, placement and
  // scale calibration put it in the scene.
  bool posed_in_camera = false;
  std::string source;  // scene.json's mesh_source: "given", "depth-lift", "http"
};

// One object's 3D mesh.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class Reconstructor {
 public:
  virtual ~Reconstructor() = default;
  virtual std::string Name() const = 0;
  // Throws spatialpin::Error naming the backend and the problem.
  virtual Reconstruction Reconstruct(const ReconstructionInput& input) const = 0;
};

}  // namespace spatialpin
