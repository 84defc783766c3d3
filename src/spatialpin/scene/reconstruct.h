#pragma once

#include <map>

#include "spatialpin/models/reconstructor.h"
#include "spatialpin/mesh/depth_lift.h"
#include "spatialpin/scene/coarse3d.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/object_fit.h"
#include "spatialpin/scene/scene.h"
#include "spatialpin/scene/template_pose.h"

namespace spatialpin {

struct ReconstructOptions {
  CoarseSceneOptions coarse;
  TemplatePoseOptions templates;
  FitOptions fit;
  DepthLiftOptions lift;
  bool use_given_meshes = true;  // false: depth-lift every object even when a mesh is given
  // Builds each object's mesh (scene/reconstructors.h); null: the frame's
  // mesh when given and use_given_meshes, else depth-lift with `lift`.
  const Reconstructor* reconstructor = nullptr;
  // id -> the image with the other objects inpainted away (the two-step
  // segmentation's), for reconstructors that look at pixels; else the frame's.
  std::map<int, cv::Mat> object_images;
  int min_mask_pixels = 30;      // smaller masks are too little to reconstruct from
  // The paper's ablations that act here (reason/ablation.h sets them, with
  // fit.align_depth / refine_pose / max_scale_iterations):
  //   false raycast_placement (no-fine): the object's centre is its 2D mask
  //     centre back-projected at that pixel's depth, on the visible surface;
  //   false object_reconstruction (no-3d): no mesh, pose search or placement:
  //     the object is its visible pixels' back-projected points and its box
  //     is theirs.
  bool raycast_placement = true;
  bool object_reconstruction = true;
  std::uint64_t seed = 0;        // support-plane RANSAC and the OBB search
};

// Stages 1–7 of the paper's coarse and fine-grained 3D understanding on one
// frame: scene size and world frame, per-object mesh (the reconstructor's),
// template pose, raycast placement, scale calibration, minimal OBB and axes.
// Objects that fail are kept with ok = false and the reason; the others are
// still produced. Throws only when the frame as a whole cannot be used (no
// camera, no depth), naming what would provide it.
Scene ReconstructScene(const Frame& frame, const ReconstructOptions& options = {});

// The same in two steps, so that a pipeline can settle the world frame (the
// VLM's canonicalization) on the very scene extents the scene will have:
// stage 1 on the frame's depth with every object's masks excluded from the
// support-plane fit (throws like ReconstructScene without camera or depth),
// then the rest in `coarse`'s world frame.
CoarseScene EstimateFrameCoarseScene(const Frame& frame, const ReconstructOptions& options = {});
Scene ReconstructScene(const Frame& frame, const CoarseScene& coarse, const ReconstructOptions& options = {});

// The object's pose, axes and size from its placed world-frame mesh: the
// minimal OBB, DESIGN.md's axis rule, tilt from world up. When the mesh comes
// in a canonical frame (`world_from_mesh_rotation`: a given or reconstructed
// model's own axes), the box along those axes is kept if it is at most
// `canonical_volume_slack` times the minimal volume: the minimal box of a cone
// or a mug leans off its natural axes to save a little volume, which would
// give the VLM a cone's "width" along a slant.
void SetAxesFromMesh(SceneObject& object, std::uint64_t seed,
                     const std::optional<Eigen::Matrix3d>& world_from_mesh_rotation = std::nullopt,
                     double canonical_volume_slack = 1.25);

}  // namespace spatialpin
