#pragma once

#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct CoarseSceneOptions {
  std::optional<ShotAngle> shot_angle;  // when set, it fixes the world frame (e.g. the VLM's conclusion)
  double plane_threshold_m = 0.01;
  int stride_px = 2;                    // back-project every n-th pixel
  double extent_percentile = 0.01;      // scene min/max are the 1st/99th percentiles: no flying pixels
};

struct CoarseScene {
  Rigid3 world_from_camera;
  std::string frame_source;
  std::optional<SupportPlane> support_plane;
  Eigen::Vector3d scene_min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d scene_max_m = Eigen::Vector3d::Zero();
};

// Stage 1 ("Coarse 3D Scene Understanding", scene size): back-projects the
// depth, fits the support plane on background pixels (outside `objects_mask`),
// builds the world frame (shot angle when given, else the plane's up normal,
// else a horizontal camera), and measures the scene's per-axis extent there.
// Throws when the depth has no valid pixel.
// `seed` drives the RANSAC plane search.
CoarseScene EstimateCoarseScene(const cv::Mat& depth_m, const PinholeCamera& camera, const cv::Mat& objects_mask,
                                const CoarseSceneOptions& options = {}, std::uint64_t seed = 0);

// The world frame once a shot angle is known (the VLM's canonicalization),
// without fitting the plane again: gravity comes from the geometry whenever
// it can. A support plane seen from above (its normal up in the image) keeps
// defining up, and the angle is only recorded in frame_source. A plane that is
// not — a table seen straight from above, or a wall — and no plane at all
// take the angle: top-down keeps the plane's normal as up, horizontal and
// bottom-up use the angle's fixed frame (the plane is then a wall). The
// extents are measured again in the chosen frame.
CoarseScene ApplyShotAngle(const CoarseScene& coarse, ShotAngle angle, const cv::Mat& depth_m,
                           const PinholeCamera& camera, const CoarseSceneOptions& options = {});

}  // namespace spatialpin
