#include "spatialpin/scene/template_pose.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/icosphere.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/render/view_sphere.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/parallel.h"

namespace spatialpin {
namespace {

struct Candidate {
  Eigen::Vector3d dir;
  double inplane = 0;
  int view_index = -1;
  double loss = 0;
};

// A template camera: the object sits on the optical axis far enough away that
// perspective is mild, its bounding sphere filling ~90% of the frame.
struct TemplateRig {
  PinholeCamera camera;
  double distance = 0;
};

TemplateRig MakeRig(const TriangleMesh& mesh, int px) {
  double radius = 0;
  for (const auto& v : mesh.vertices) radius = std::max(radius, static_cast<double>(v.norm()));
  TemplateRig rig;
  rig.distance = 10.0 * radius;
  const double f = 0.45 * px * rig.distance / radius;
  rig.camera.fx = rig.camera.fy = f;
  rig.camera.cx = rig.camera.cy = (px - 1) / 2.0;
  rig.camera.width = rig.camera.height = px;
  return rig;
}

MaskShape RenderShape(const MaskMesh& mesh, const TemplateRig& rig, const Eigen::Vector3d& dir, double inplane,
                      cv::Mat& buffer) {
  const Sim3 camera_from_object(1.0, CameraFromObjectForView(dir, inplane), {0, 0, rig.distance});
  RenderMask(mesh, camera_from_object, rig.camera, buffer);
  return DescribeMask(buffer);
}

// Scores candidates in parallel; each worker owns its render buffer.
void Score(std::vector<Candidate>& cands, const MaskMesh& mesh, const TemplateRig& rig, const MaskShape& observed,
           const TemplateLossWeights& w, int threads) {
  ParallelFor(static_cast<int>(cands.size()), threads, [&](int begin, int end) {
    cv::Mat buffer;
    for (int i = begin; i < end; ++i) {
      const MaskShape s = RenderShape(mesh, rig, cands[i].dir, cands[i].inplane, buffer);
      cands[i].loss = s.valid ? TemplateLoss(observed, s, w) : 1e9;
    }
  });
}

Eigen::Vector3d Perturb(const Eigen::Vector3d& dir, double angle, double azimuth) {
  const Eigen::Vector3d ref = std::abs(dir.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d a = dir.cross(ref).normalized();
  const Eigen::Vector3d b = dir.cross(a);
  const Eigen::Vector3d axis = std::cos(azimuth) * a + std::sin(azimuth) * b;
  return (Eigen::AngleAxisd(angle, axis) * dir).normalized();
}

}  // namespace

Eigen::Quaterniond CameraFromObjectForView(const Eigen::Vector3d& view_dir, double inplane_rad) {
  // Rolling the camera by theta about its optical axis: camera_from_object becomes Rz(-theta) * camera_from_object.
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(-inplane_rad, Eigen::Vector3d::UnitZ()));
  return (roll * CameraLookingAt(Eigen::Vector3d::Zero(), view_dir, 1.0).rotation).normalized();
}

TemplatePose EstimateTemplatePose(const TriangleMesh& triangles, const cv::Mat& mask, const PinholeCamera& camera,
                                  const TemplatePoseOptions& opt) {
  if (triangles.empty()) throw Error("template pose: the mesh is empty");
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < 8) throw Error("template pose: the mask has too few pixels to match");
  // An off-centre object is seen along the ray through its mask centre. Warp
  // the mask into a virtual camera looking along that ray (the homography
  // K R^T K^-1), where the object sits on the optical axis as in the templates.
  const Eigen::Vector2d center(m.m10 / m.m00, m.m01 / m.m00);
  const Eigen::Quaterniond real_from_virtual =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), camera.Ray(center));
  const Eigen::Matrix3d h = camera.K() * real_from_virtual.toRotationMatrix().transpose() * camera.K().inverse();
  cv::Mat hcv(3, 3, CV_64F), rectified;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) hcv.at<double>(r, c) = h(r, c);
  cv::warpPerspective(mask, rectified, hcv, mask.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  MaskShape observed = DescribeMask(rectified);
  if (!observed.valid) observed = DescribeMask(mask);  // larger than the frame once rectified
  if (!observed.valid) throw Error("template pose: the mask has too few pixels to match");
  const TemplateRig rig = MakeRig(triangles, opt.template_px);
  const MaskMesh mesh(triangles);
  const std::vector<Eigen::Vector3d> dirs = IcosphereDirections(opt.icosphere_level);

  // 1. Render every view once and read its silhouette's orientation.
  std::vector<MaskShape> upright(dirs.size());
  ParallelFor(static_cast<int>(dirs.size()), opt.threads, [&](int begin, int end) {
    cv::Mat buffer;
    for (int i = begin; i < end; ++i) upright[i] = RenderShape(mesh, rig, dirs[i], 0.0, buffer);
  });

  // 2. Hu moments ignore the in-plane angle: rank the views by them and keep
  // the best. Per kept view, the in-plane angles that turn its major axis onto
  // the observed one (rolling the camera by theta turns the image by -theta),
  // both ways round; nearly round silhouettes have no major axis and try a
  // circle of angles on fewer views. Scoring these with the full loss finds
  // the in-plane angle without sweeping it for every view.
  std::vector<int> order;
  for (size_t i = 0; i < dirs.size(); ++i)
    if (upright[i].valid) order.push_back(static_cast<int>(i));
  const bool round = observed.anisotropy < 0.1;
  const int keep = std::min<int>(round ? opt.round_views : opt.ranked_views, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + keep, order.end(), [&](int a, int b) {
    return HuDistance(observed, upright[a]) < HuDistance(observed, upright[b]);
  });
  std::vector<Candidate> cands;
  for (int k = 0; k < keep; ++k) {
    const int i = order[k];
    if (round || upright[i].anisotropy < 0.1) {
      for (int a = 0; a < opt.inplane_steps; a += 3)
        cands.push_back({dirs[i], 2.0 * M_PI * a / opt.inplane_steps, i, 0.0});
    } else {
      const double theta = upright[i].orientation - observed.orientation;
      cands.push_back({dirs[i], theta, i, 0.0});
      cands.push_back({dirs[i], theta + M_PI, i, 0.0});
    }
  }
  if (cands.empty()) throw Error("template pose: no view of the mesh renders a silhouette");
  Score(cands, mesh, rig, observed, opt.weights, opt.threads);
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.loss < b.loss; });
  Candidate best = cands.front();
  int scored = static_cast<int>(dirs.size() + cands.size());

  // 3. Refine: finer directions around the best view and finer in-plane angles,
  // halving the step each round.
  if (opt.refine) {
    double dir_step = 0.5 * std::acos(std::clamp(dirs[0].dot(dirs[1]), -1.0, 1.0));
    double roll_step = M_PI / opt.inplane_steps;
    for (int round = 0; round < 3; ++round) {
      std::vector<Candidate> local;
      for (int a = 0; a < 6; ++a)
        for (int r = -1; r <= 1; ++r)
          local.push_back({Perturb(best.dir, dir_step, a * M_PI / 3), best.inplane + r * roll_step, best.view_index, 0});
      for (int r : {-1, 1}) local.push_back({best.dir, best.inplane + r * roll_step, best.view_index, 0});
      Score(local, mesh, rig, observed, opt.weights, opt.threads);
      scored += static_cast<int>(local.size());
      for (const auto& c : local)
        if (c.loss < best.loss) best = c;
      dir_step *= 0.5;
      roll_step *= 0.5;
    }
  }

  // Hypotheses: the refined best, then the next distinct candidates.
  auto to_real = [&](const Candidate& c) {
    return (real_from_virtual * CameraFromObjectForView(c.dir, c.inplane)).normalized();
  };
  std::vector<Eigen::Quaterniond> distinct = {to_real(best)};
  for (const Candidate& c : cands) {
    if (static_cast<int>(distinct.size()) >= opt.hypotheses) break;
    const Eigen::Quaterniond q = to_real(c);
    bool far = true;
    for (const auto& d : distinct) far = far && q.angularDistance(d) > opt.hypothesis_separation_rad;
    if (far) distinct.push_back(q);
  }
  const Eigen::Vector3d ray = camera.Ray(center);
  const Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity() - 2.0 * ray * ray.transpose();

  TemplatePose out;
  out.camera_from_object = distinct.front();
  for (const auto& q : distinct) {
    out.hypotheses.push_back(q);
    out.hypotheses.push_back(Eigen::Quaterniond(mirror * q.toRotationMatrix() * mirror).normalized());
  }
  out.match.used = true;
  out.match.view_index = best.view_index;
  out.match.view_direction = best.dir;
  out.match.inplane_rad = std::remainder(best.inplane, 2.0 * M_PI);
  out.match.score = best.loss;
  out.match.views_scored = scored;
  return out;
}

}  // namespace spatialpin
