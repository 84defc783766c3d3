#include "spatialpin/synth/synth_scene.h"

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin::synth {

void SynthOptions::Validate() const {
  if (width < 32 || height < 32 || width > 8192 || height > 8192)
    throw Error(fmt::format("synth: image size {}x{} must be within 32..8192 pixels per side", width, height));
  if (min_objects < 1 || max_objects > 7 || min_objects > max_objects)
    throw Error(fmt::format("synth: --min-objects {} and --max-objects {} must satisfy 1 <= min <= max <= 7",
                            min_objects, max_objects));
  if (!(depth_noise_rel >= 0 && depth_noise_rel <= 0.5))
    throw Error(fmt::format("synth: --depth-noise {} must be within [0, 0.5]", depth_noise_rel));
  if (!(depth_scale_error >= 0 && depth_scale_error < 1))
    throw Error(fmt::format("synth: --depth-scale-error {} must be within [0, 1)", depth_scale_error));
  if (mask_erode_px < 0 || mask_dilate_px < 0 || mask_erode_px > 50 || mask_dilate_px > 50)
    throw Error(fmt::format("synth: --mask-erode {} and --mask-dilate {} must be within 0..50 pixels", mask_erode_px,
                            mask_dilate_px));
}

std::string ToString(Shot s) {
  switch (s) {
    case Shot::kHorizontal: return "horizontal";
    case Shot::kOblique: return "oblique";
    case Shot::kTopDown: return "top-down";
  }
  return "oblique";
}

std::string ToString(Shape s) {
  switch (s) {
    case Shape::kBox: return "box";
    case Shape::kCylinder: return "cylinder";
    case Shape::kSphere: return "sphere";
    case Shape::kCone: return "cone";
    case Shape::kMug: return "mug";
  }
  return "box";
}

std::string ToString(Placement p) {
  switch (p) {
    case Placement::kUpright: return "upright";
    case Placement::kTilted: return "tilted";
    case Placement::kLying: return "lying";
  }
  return "upright";
}

const std::vector<NamedColor>& Palette() {
  static const std::vector<NamedColor> palette = {
      {"red", {0.85f, 0.10f, 0.10f}},   {"green", {0.10f, 0.65f, 0.15f}},  {"blue", {0.12f, 0.25f, 0.85f}},
      {"yellow", {0.95f, 0.85f, 0.10f}}, {"orange", {0.98f, 0.50f, 0.05f}}, {"purple", {0.50f, 0.15f, 0.65f}},
      {"white", {0.95f, 0.95f, 0.95f}},  {"black", {0.08f, 0.08f, 0.08f}},  {"brown", {0.45f, 0.25f, 0.10f}},
      {"pink", {0.98f, 0.55f, 0.70f}},   {"grey", {0.50f, 0.50f, 0.50f}},   {"cyan", {0.10f, 0.80f, 0.85f}},
  };
  return palette;
}

Eigen::Vector3d SynthScene::UpCamera() const { return world_from_camera.rotation.inverse() * Eigen::Vector3d::UnitZ(); }

}  // namespace spatialpin::synth
