#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/mesh/triangle_mesh.h"
#include "spatialpin/image/mask_shape.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct TemplatePoseOptions {
  int icosphere_level = 3;     // 642 view directions
  int inplane_steps = 36;      // in-plane resolution for round silhouettes (10 degrees); refinement halves it
  int ranked_views = 200;      // views kept from the Hu ranking for the full loss
  int round_views = 48;        // the same when the silhouette is nearly round (a circle of angles each)
  int template_px = 128;       // template render size
  bool refine = true;          // finer views and in-plane angles around the argmin
  int hypotheses = 5;          // distinct rotations kept (plus their mirrors)
  double hypothesis_separation_rad = 20.0 * M_PI / 180.0;
  TemplateLossWeights weights;
  int threads = 0;             // 0 = all cores
};

struct TemplatePose {
  Eigen::Quaterniond camera_from_object;  // rotation seen by the real camera
  TemplateMatch match;
  // Distinct low-loss rotations, best first (the best is camera_from_object),
  // each followed by its mirror through the plane normal to the viewing ray:
  // a silhouette cannot tell them apart, the depth in FitObject can.
  std::vector<Eigen::Quaterniond> hypotheses;
};

// Rotation of a camera that looks at the object origin from `view_dir`
// (object frame, object -> camera), rolled by `inplane_rad` about its optical
// axis: the rotation part of camera_from_object.
Eigen::Quaterniond CameraFromObjectForView(const Eigen::Vector3d& view_dir, double inplane_rad);

// Finds the object's rotation from its occlusion-free mask by matching
// silhouettes rendered from icosphere viewpoints (the paper's template loss,
// then in-plane angles and a local refinement). `camera` is the image's
// camera: the mask is first rectified into a virtual camera looking along the
// ray through the mask centre, and the template rotation is composed with
// that camera's rotation.
TemplatePose EstimateTemplatePose(const TriangleMesh& mesh_object, const cv::Mat& mask, const PinholeCamera& camera,
                                  const TemplatePoseOptions& options = {});

}  // namespace spatialpin
