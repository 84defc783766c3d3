#include "spatialpin/scene/object_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/scene/roi_view.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr double kDepthClipM = 0.05;  // residuals beyond this are occluders or mixed pixels

double Radius(const TriangleMesh& mesh) {
  double r = 0;
  for (const auto& v : mesh.vertices) r = std::max(r, static_cast<double>(v.norm()));
  return r;
}

cv::Mat VisibleOrShape(const ObjectObservation& obs) {
  return obs.visible_mask.empty() ? obs.shape_mask : obs.visible_mask;
}

// Moves the object along its viewing ray so that the rendered surface meets
// the measured depth: the centre sits behind the visible surface, not on it.
// Eq. 7 starts it on the surface, up to an object radius away, so the first
// pass accepts residuals that large; later passes drop occluders and mixed
// pixels.
void AlignDepth(const RoiView& roi, const MaskMesh& mesh, Sim3& camera_from_object, double radius_m) {
  double clip = std::max(kDepthClipM, 2.0 * radius_m);
  for (int i = 0; i < 4; ++i) {
    const auto offset = MedianDepthOffset(roi, RenderInRoi(roi, mesh, camera_from_object, true), clip);
    clip = kDepthClipM;
    if (!offset) return;
    const Eigen::Vector3d t = camera_from_object.translation;
    camera_from_object.translation = t * ((t.z() + *offset) / t.z());
    if (std::abs(*offset) < 1e-4) return;
  }
}

// Silhouette disagreement plus, with depth, the mean truncated depth residual.
double FitCost(const RoiView& roi, const MaskMesh& mesh, const Sim3& camera_from_object) {
  const bool with_depth = !roi.depth_m.empty();
  const RoiRender r = RenderInRoi(roi, mesh, camera_from_object, with_depth);
  double cost = 1.0 - MaskIou(r.mask, roi.shape_mask);
  if (!with_depth) return cost;
  double sum = 0;
  int n = 0;
  for (int y = 0; y < roi.depth_m.rows; ++y) {
    const float* obs = roi.depth_m.ptr<float>(y);
    const float* ren = r.depth.ptr<float>(y);
    const uint8_t* vis = roi.visible_mask.ptr<uint8_t>(y);
    for (int x = 0; x < roi.depth_m.cols; ++x) {
      if (!vis[x] || obs[x] <= 0) continue;
      // A visible pixel the render misses counts as a full residual.
      sum += ren[x] > 0 ? std::min<double>(std::abs(obs[x] - ren[x]), kDepthClipM) : kDepthClipM;
      ++n;
    }
  }
  return n > 0 ? cost + sum / n / kDepthClipM : cost;
}

// Deterministic pattern search over a rotation vector (about the object
// centre, camera frame) and a translation, halving steps when no move helps.
double RefinePose(const RoiView& roi, const MaskMesh& mesh, Sim3& camera_from_object, double object_radius) {
  double best = FitCost(roi, mesh, camera_from_object);
  double rot_step = 8.0 * M_PI / 180.0;
  double trans_step = 0.1 * object_radius;
  const double min_rot = 0.2 * M_PI / 180.0, min_trans = 0.0005;
  int evals = 0;
  while ((rot_step > min_rot || trans_step > min_trans) && evals < 600) {
    bool improved = false;
    for (int axis = 0; axis < 6; ++axis) {
      for (int sign : {1, -1}) {
        Sim3 trial = camera_from_object;
        if (axis < 3) {
          if (rot_step <= min_rot) continue;
          trial.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(sign * rot_step, Eigen::Vector3d::Unit(axis))) * trial.rotation;
        } else {
          if (trans_step <= min_trans) continue;
          trial.translation[axis - 3] += sign * trans_step;
        }
        const double c = FitCost(roi, mesh, trial);
        ++evals;
        if (c < best - 1e-9) {
          best = c;
          camera_from_object = trial;
          improved = true;
          break;
        }
      }
    }
    if (!improved) {
      rot_step *= 0.5;
      trans_step *= 0.5;
    }
  }
  return best;
}

}  // namespace

Placement RaycastPlacement(const ObjectObservation& obs) {
  const cv::Moments m = cv::moments(obs.shape_mask, true);
  if (m.m00 < 1) throw Error("placement: the mask is empty");
  Placement p;
  p.mask_center_px = {m.m10 / m.m00, m.m01 / m.m00};
  if (obs.depth_m.empty()) throw Error("placement: no metric depth (give depth.png or --depth onnx:MODEL)");

  cv::Mat interior;
  const cv::Mat vis = VisibleOrShape(obs);
  cv::erode(vis, interior, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  if (cv::countNonZero(interior) < 10) interior = vis;
  std::vector<float> depths;
  for (int y = 0; y < interior.rows; ++y) {
    const uint8_t* in = interior.ptr<uint8_t>(y);
    const float* d = obs.depth_m.ptr<float>(y);
    for (int x = 0; x < interior.cols; ++x)
      if (in[x] && d[x] > 0) depths.push_back(d[x]);
  }
  if (depths.empty()) throw Error("placement: no valid depth inside the object's mask");
  auto mid = depths.begin() + depths.size() / 2;
  std::nth_element(depths.begin(), mid, depths.end());
  p.depth_m = *mid;
  p.center_camera = obs.camera.BackProject(p.mask_center_px, p.depth_m);
  return p;
}

double ContourArcLength(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  double best = 0, best_area = -1;
  for (const auto& c : contours) {
    const double a = cv::contourArea(c);
    if (a > best_area) {
      best_area = a;
      best = cv::arcLength(c, true);
    }
  }
  return best;
}

ScaleCalibration CalibrateScale(const TriangleMesh& triangles, Sim3& camera_from_object, const ObjectObservation& obs,
                                const FitOptions& opt) {
  const MaskMesh mesh(triangles);
  // Arc lengths are compared at the same resolution, so a larger ROI than the
  // refinement's keeps pixelisation out of the ratio.
  const RoiView roi = MakeRoiView(obs.camera, obs.shape_mask, obs.visible_mask, obs.depth_m, 2 * opt.roi_px, 0.5);
  const double target = ContourArcLength(roi.shape_mask);
  ScaleCalibration out;
  for (int i = 0; i < opt.max_scale_iterations; ++i) {
    const double rendered = ContourArcLength(RenderInRoi(roi, mesh, camera_from_object, false).mask);
    if (rendered <= 0 || target <= 0) break;
    double ratio = target / rendered;
    if (opt.max_scale_ratio > 0) {
      const double growth = opt.max_scale_growth > 0 ? opt.max_scale_growth : opt.max_scale_ratio;
      ratio = std::clamp(out.ratio * ratio, 1 / opt.max_scale_ratio, growth) / out.ratio;
    }
    if (std::abs(ratio - 1.0) <= opt.scale_tolerance) break;
    camera_from_object.scale *= ratio;
    out.ratio *= ratio;
    ++out.iterations;
    if (opt.align_depth && !roi.depth_m.empty())
      AlignDepth(roi, mesh, camera_from_object, camera_from_object.scale * Radius(triangles));
  }
  return out;
}

FitResult FitObject(const TriangleMesh& triangles, const std::vector<Eigen::Quaterniond>& rotations,
                    double initial_scale, const ObjectObservation& obs, const FitOptions& opt) {
  const MaskMesh mesh(triangles);
  if (rotations.empty()) throw Error("fit: no rotation hypothesis");
  FitResult out;
  out.placement = RaycastPlacement(obs);
  const RoiView roi = MakeRoiView(obs.camera, obs.shape_mask, obs.visible_mask, obs.depth_m, opt.roi_px);

  struct Trial {
    Sim3 pose;
    double cost;
    int index;
  };
  std::vector<Trial> trials;
  for (size_t i = 0; i < rotations.size(); ++i) {
    Sim3 pose(initial_scale, rotations[i], out.placement.center_camera);
    if (opt.align_depth) AlignDepth(roi, mesh, pose, initial_scale * Radius(triangles));
    trials.push_back({pose, FitCost(roi, mesh, pose), static_cast<int>(i)});
  }
  std::stable_sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.cost < b.cost; });
  if (opt.refine_pose) {
    const int n = std::min<int>(opt.refine_hypotheses, static_cast<int>(trials.size()));
    for (int i = 0; i < n; ++i) trials[i].cost = RefinePose(roi, mesh, trials[i].pose, initial_scale * Radius(triangles));
    std::stable_sort(trials.begin(), trials.begin() + n, [](const Trial& a, const Trial& b) { return a.cost < b.cost; });
  }
  out.camera_from_object = trials.front().pose;
  out.hypothesis = trials.front().index;
  const ScaleCalibration cal = CalibrateScale(triangles, out.camera_from_object, obs, opt);
  out.scale_ratio = cal.ratio;
  out.scale_iterations = cal.iterations;
  out.final_iou = MaskIou(RenderInRoi(roi, mesh, out.camera_from_object, false).mask, roi.shape_mask);
  out.final_cost = FitCost(roi, mesh, out.camera_from_object);
  return out;
}

}  // namespace spatialpin
