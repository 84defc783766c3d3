#include "spatialpin/scene/coarse3d.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/plane_fit.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double Percentile(std::vector<double>& v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// The back-projected valid depth pixels (every stride-th), and those outside
// the dilated objects mask.
struct ScenePoints {
  std::vector<Eigen::Vector3d> all, background;
};
ScenePoints BackProjectScene(const cv::Mat& depth_m, const PinholeCamera& camera, const cv::Mat& objects_mask,
                             int stride_px) {
  cv::Mat excluded;
  if (!objects_mask.empty())
    cv::dilate(objects_mask, excluded, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  ScenePoints points;
  for (int v = 0; v < depth_m.rows; v += stride_px) {
    const float* d = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; u += stride_px) {
      if (!(d[u] > 0)) continue;
      const Eigen::Vector3d p = camera.BackProject({u, v}, d[u]);
      points.all.push_back(p);
      if (excluded.empty() || !excluded.at<uint8_t>(v, u)) points.background.push_back(p);
    }
  }
  if (points.all.empty()) throw Error("scene size: the depth map has no valid pixel");
  return points;
}

// Puts `out` in `world_from_camera`: the plane's height and the extents.
void SetWorldFrame(CoarseScene& out, const Rigid3& world_from_camera, std::string source,
                   const std::vector<Eigen::Vector3d>& all, const CoarseSceneOptions& opt) {
  out.world_from_camera = world_from_camera;
  out.frame_source = std::move(source);
  if (out.support_plane) {
    // The camera sits at the world origin; the plane is offset_camera away from it along -up.
    const Eigen::Vector3d on_plane = -out.support_plane->offset_camera * out.support_plane->up_camera;
    out.support_plane->height_world = (out.world_from_camera * on_plane).z();
  }
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> c(all.size());
    for (size_t i = 0; i < all.size(); ++i) c[i] = (out.world_from_camera * all[i])[axis];
    out.scene_min_m[axis] = Percentile(c, opt.extent_percentile);
    out.scene_max_m[axis] = Percentile(c, 1.0 - opt.extent_percentile);
  }
}

}  // namespace

CoarseScene EstimateCoarseScene(const cv::Mat& depth_m, const PinholeCamera& camera, const cv::Mat& objects_mask,
                                const CoarseSceneOptions& opt, std::uint64_t seed) {
  const ScenePoints points = BackProjectScene(depth_m, camera, objects_mask, opt.stride_px);
  CoarseScene out;
  std::optional<PlaneFit> plane;
  if (points.background.size() >= 50) {
    PlaneFitOptions po;
    po.threshold_m = opt.plane_threshold_m;
    po.seed = seed;
    po.min_inlier_fraction = 0.05;
    try {
      plane = FitSupportPlaneRansac(points.background, po);
    } catch (const Error&) {
      // no plane: the frame falls back on the shot angle
    }
  }
  if (plane) {
    SupportPlane sp;
    sp.up_camera = plane->plane.normal;
    sp.offset_camera = plane->plane.offset;
    sp.inliers = static_cast<int>(plane->inliers.size());
    out.support_plane = sp;
  }
  if (opt.shot_angle)
    SetWorldFrame(out, WorldFromCameraForShotAngle(*opt.shot_angle), "shot-angle:" + ToString(*opt.shot_angle),
                  points.all, opt);
  else if (plane)
    SetWorldFrame(out, WorldFromCameraForUp(plane->plane.normal), "support-plane", points.all, opt);
  else
    SetWorldFrame(out, WorldFromCameraForShotAngle(ShotAngle::kHorizontal),
                  "shot-angle:horizontal (default: no support plane found)", points.all, opt);
  return out;
}

CoarseScene ApplyShotAngle(const CoarseScene& cs, ShotAngle angle, const cv::Mat& depth_m,
                           const PinholeCamera& camera, const CoarseSceneOptions& opt) {
  const std::string said = ToString(angle);
  CoarseScene out = cs;
  if (cs.support_plane && FacesUpInImage(cs.support_plane->up_camera)) {
    out.frame_source = "support-plane (shot angle: " + said + ")";
    return out;
  }
  const std::vector<Eigen::Vector3d> all = BackProjectScene(depth_m, camera, cv::Mat(), opt.stride_px).all;
  if (angle == ShotAngle::kTopDown && cs.support_plane)
    SetWorldFrame(out, WorldFromCameraForUp(cs.support_plane->up_camera),
                  "support-plane (shot angle: top-down: the plane is the floor or table)", all, opt);
  else
    SetWorldFrame(out, WorldFromCameraForShotAngle(angle), "shot-angle:" + said, all, opt);
  return out;
}

}  // namespace spatialpin
