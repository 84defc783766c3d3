#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "spatialpin/synth/synth_random.h"
#include "spatialpin/synth/synth_scene.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"
#include "spatialpin/geometry/heading.h"

namespace spatialpin::synth {
namespace {

constexpr int kSegments = 32;
constexpr int kSphereLevel = 3;
constexpr double kImageMarginPx = 2.0;
constexpr int kObjectTries = 100;
constexpr int kLayoutTries = 50;

// Canonical primitive whose largest extent is `s` metres, proportions random.
Primitive SamplePrimitive(SynthRng& rng, Shape shape, double s) {
  switch (shape) {
    case Shape::kBox: {
      Eigen::Vector3d d(rng.Uniform(0.35, 1), rng.Uniform(0.35, 1), rng.Uniform(0.35, 1));
      d *= s / d.maxCoeff();
      return MakeBox(d.x(), d.y(), d.z());
    }
    case Shape::kCylinder:
    case Shape::kCone: {
      const double q = shape == Shape::kCylinder ? rng.Uniform(0.2, 0.7) : rng.Uniform(0.25, 0.6);  // r / h
      const double h = 2 * q > 1 ? s / (2 * q) : s;
      return shape == Shape::kCylinder ? MakeCylinder(q * h, h, kSegments) : MakeCone(q * h, h, kSegments);
    }
    case Shape::kSphere: return MakeSphere(s / 2, kSphereLevel);
    case Shape::kMug: {
      const double q = rng.Uniform(0.9, 1.4);  // h / (2r)
      const double w_per_r = 2 + kMugHandleReach, h_per_r = 2 * q;
      const double r = s / std::max(w_per_r, h_per_r);
      return MakeMug(r, h_per_r * r, kSegments);
    }
  }
  throw Error("synth: unknown shape");
}

Placement SamplePlacement(SynthRng& rng, Shape shape) {
  const double u = rng.Uniform01();
  if (shape == Shape::kSphere) return Placement::kUpright;  // a sphere has no visible lean
  if (u < 0.5) return Placement::kUpright;
  if (u < 0.8 || shape == Shape::kCone) return Placement::kTilted;  // a lying cone would rest on its rim only
  return Placement::kLying;
}


// Rotation for a placement: upright turns about z; tilted leans by `lean`
// about a random horizontal axis after the turn; lying turns the shape onto
// its side (90° about its own x axis) before the turn.
Eigen::Matrix3d SampleRotation(SynthRng& rng, Placement placement, double& lean) {
  const double yaw = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  switch (placement) {
    case Placement::kUpright: lean = 0; return RotationAboutZ(yaw);
    case Placement::kTilted: {
      lean = rng.Uniform(10, 35) * kDeg;
      const double phi = rng.Uniform(-std::numbers::pi, std::numbers::pi);
      const Eigen::Vector3d axis(std::cos(phi), std::sin(phi), 0);
      return Eigen::AngleAxisd(lean, axis).toRotationMatrix() * RotationAboutZ(yaw);
    }
    case Placement::kLying:
      lean = std::numbers::pi / 2;
      return RotationAboutZ(yaw) * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  return Eigen::Matrix3d::Identity();
}

struct Footprint {
  Eigen::Vector2d center;
  double radius;
};

struct Camera {
  Shot shot;
  double pitch, fov, distance, height;
  Eigen::Vector2d center;
};

Camera SampleCamera(SynthRng& rng) {
  Camera c;
  const double u = rng.Uniform01();
  c.shot = u < 0.3 ? Shot::kHorizontal : (u < 0.75 ? Shot::kOblique : Shot::kTopDown);
  c.fov = rng.Uniform(40, 75) * kDeg;
  c.distance = rng.Uniform(0.4, 2.5);
  switch (c.shot) {
    case Shot::kHorizontal: {
      // A little above the table: the scene centre a bit below the optical axis.
      c.pitch = rng.Uniform(0, 12) * kDeg;
      const double below = c.pitch + rng.Uniform(0.15, 0.45) * c.fov / 2;
      c.height = std::min(0.6, c.distance * std::tan(below));
      c.center = {0, c.distance};
      break;
    }
    case Shot::kOblique: c.pitch = rng.Uniform(20, 60) * kDeg; break;
    case Shot::kTopDown: c.pitch = rng.Uniform(85, 90) * kDeg; break;
  }
  if (c.shot != Shot::kHorizontal) {  // the optical axis meets the table at the scene centre
    c.height = c.distance * std::sin(c.pitch);
    c.center = {0, c.distance * std::cos(c.pitch)};
  }
  return c;
}

// One object of `shape` placed on the table without touching `placed`, fully
// in view; nullopt when no try succeeds.
std::optional<SynthObject> PlaceObject(SynthRng& rng, Shape shape, const SynthScene& scene, const Camera& cam,
                                       const std::vector<Footprint>& placed, Footprint& footprint) {
  const double view = cam.distance * std::tan(cam.fov / 2);  // half the view height at the scene centre
  const double s_min = std::max(0.03, 0.12 * view), s_max = std::min(0.40, 0.5 * view);
  const double scene_radius = 0.6 * view;
  const Rigid3 camera_from_world = scene.world_from_camera.Inverse();
  for (int t = 0; t < kObjectTries; ++t) {
    SynthObject o;
    o.shape = shape;
    o.primitive = SamplePrimitive(rng, shape, rng.Uniform(s_min, std::max(s_min, s_max)));
    o.placement = SamplePlacement(rng, shape);
    const Eigen::Matrix3d r = SampleRotation(rng, o.placement, o.lean_rad);
    double min_z = INFINITY, radius = 0;
    for (const auto& v : o.primitive.mesh.vertices) {
      const Eigen::Vector3d p = r * v.cast<double>();
      min_z = std::min(min_z, p.z());
      radius = std::max(radius, p.head<2>().norm());
    }
    // Some objects go right behind an earlier one, seen from the camera, so
    // that scenes have occlusions; the rest spread over the scene disc.
    Eigen::Vector2d xy;
    if (!placed.empty() && rng.Chance(0.4)) {
      const Footprint& anchor = placed[rng.Int(0, static_cast<int>(placed.size()) - 1)];
      Eigen::Vector2d dir = anchor.center;
      dir = dir.norm() > 1e-6 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(0, 1);
      const Eigen::Vector2d side(dir.y(), -dir.x());
      xy = anchor.center + dir * (anchor.radius + radius + rng.Uniform(kFootprintGapM, 0.05)) +
           side * rng.Uniform(-0.6, 0.6) * anchor.radius;
    } else {
      const double rho = scene_radius * std::sqrt(rng.Uniform01()), a = rng.Uniform(0, 2 * std::numbers::pi);
      xy = cam.center + rho * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    bool clear = (xy - cam.center).norm() < 2 * cam.distance;  // stays well on the table
    for (const auto& f : placed) clear = clear && (f.center - xy).norm() >= f.radius + radius + kFootprintGapM;
    if (!clear) continue;
    o.world_from_object = Rigid3(r, Eigen::Vector3d(xy.x(), xy.y(), scene.table_z - min_z));
    if (!InsideImage(o.primitive.mesh, camera_from_world * o.world_from_object, scene.camera)) continue;
    footprint = {xy, radius};
    return o;
  }
  return std::nullopt;
}

}  // namespace

bool InsideImage(const TriangleMesh& mesh, const Rigid3& camera_from_object, const PinholeCamera& camera) {
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = camera_from_object * v.cast<double>();
    if (p.z() < 0.05) return false;
    const Eigen::Vector2d uv = camera.Project(p);
    if (uv.x() < kImageMarginPx || uv.y() < kImageMarginPx || uv.x() > camera.width - 1 - kImageMarginPx ||
        uv.y() > camera.height - 1 - kImageMarginPx)
      return false;
  }
  return true;
}

SynthScene SampleScene(uint64_t seed, int index, int attempt, const SynthOptions& options) {
  options.Validate();
  SynthRng rng(MixSeed(seed, static_cast<uint64_t>(index), static_cast<uint64_t>(attempt)));
  for (int layout = 0; layout < kLayoutTries; ++layout) {
    const Camera cam = SampleCamera(rng);
    SynthScene scene;
    scene.index = index;
    scene.name = fmt::format("scene_{:04d}", index);
    scene.shot = cam.shot;
    scene.pitch_rad = cam.pitch;
    scene.fov_v_rad = cam.fov;
    scene.distance_m = cam.distance;
    scene.camera = PinholeCamera::FromVerticalFov(cam.fov, options.width, options.height);
    scene.world_from_camera = WorldFromCameraForUp(Eigen::Vector3d(0, -std::cos(cam.pitch), -std::sin(cam.pitch)));
    scene.table_z = -cam.height;
    scene.scene_center_xy = cam.center;
    // Always drawn, so that the knob changes the factor and nothing else.
    scene.depth_scale_factor = 1 + options.depth_scale_error * (2 * rng.Uniform01() - 1);
    scene.checker_table = rng.Chance(0.3);

    const int wanted = rng.Int(options.min_objects, options.max_objects);
    std::vector<int> colors(Palette().size());
    for (size_t i = 0; i < colors.size(); ++i) colors[i] = static_cast<int>(i);
    for (int i = static_cast<int>(colors.size()) - 1; i > 0; --i) std::swap(colors[i], colors[rng.Int(0, i)]);

    std::vector<Footprint> placed;
    for (int k = 0; k < wanted; ++k) {
      const Shape shape = static_cast<Shape>(rng.Int(0, 4));
      Footprint footprint{};
      auto object = PlaceObject(rng, shape, scene, cam, placed, footprint);
      if (!object) continue;
      object->id = static_cast<int>(scene.objects.size());
      object->color = Palette()[colors[k]];
      object->name = object->color.name + " " + ToString(shape);
      placed.push_back(footprint);
      scene.objects.push_back(std::move(*object));
    }
    if (static_cast<int>(scene.objects.size()) >= options.min_objects) return scene;
  }
  throw Error(fmt::format("synth: scene {} (seed {}): no layout with {} objects fits a {}x{} image after {} tries",
                          index, seed, options.min_objects, options.width, options.height, kLayoutTries));
}

}  // namespace spatialpin::synth
