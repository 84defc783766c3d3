#include "spatialpin/reason/context_text.h"
#include "spatialpin/util/units.h"

#include <cmath>

#include <fmt/format.h>

namespace spatialpin {

namespace {


std::string Vec(const Eigen::Vector3d& v, int decimals) {
  return fmt::format("[{}, {}, {}]", FormatFixed(v.x(), decimals), FormatFixed(v.y(), decimals),
                     FormatFixed(v.z(), decimals));
}

}  // namespace

std::string FormatFixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.front() == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

std::string FormatCm(double m) { return FormatFixed(kCmPerM * m, 1) + " cm"; }

std::string AxisDirectionWord(const Eigen::Vector3d& a) {
  int k = 0;
  if (std::abs(a.y()) > std::abs(a[k])) k = 1;
  if (std::abs(a.z()) > std::abs(a[k])) k = 2;
  static const char* kWords[3][2] = {{"right", "left"}, {"back", "front"}, {"up", "down"}};
  return kWords[k][a[k] >= 0 ? 0 : 1];
}

std::string SpatialContextHeader(const Scene& scene) {
  return fmt::format(
      "Coordinate system: all positions and sizes are in centimetres in one right-handed 3D frame. "
      "The positive x-axis [1, 0, 0] points to the right, the positive y-axis [0, 1, 0] points away from the "
      "viewer (into the scene, so larger y is farther), and the positive z-axis [0, 0, 1] points up. "
      "The camera is at {} cm. "
      "For each object: its 3D center [x, y, z]; its local X-, Y- and Z-axes as unit vectors in this frame, each "
      "labelled with the direction it points to most; its size along its own X, Y and Z axes (width x depth x "
      "height); and, for each direction (left, right, front = toward the viewer, back, above, below, and the "
      "diagonals front-left, front-right, back-left, back-right), the closest other object that way with the "
      "distance between the two centres.\n",
      Vec(kCmPerM * scene.world_from_camera.translation, 1));
}

std::string ObjectContextText(const SceneObject& o, const ObjectRelations* relations) {
  if (!o.ok) {
    return fmt::format("Obj {} ({}) could not be reconstructed: {}\n", o.id, o.name,
                       o.failure_reason.empty() ? "no reason given" : o.failure_reason);
  }
  std::string text = fmt::format("Obj {} ({}) spatial context: 3D center: {} cm", o.id, o.name,
                                 Vec(kCmPerM * o.Center(), 1));
  static const char* kAxisNames[3] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = o.Axis(i);
    text += fmt::format("; {}-axis ({}): {}", kAxisNames[i], AxisDirectionWord(axis), Vec(axis, 4));
  }
  const Eigen::Vector3d size_cm = kCmPerM * o.size_m;
  text += fmt::format("\nObj {} size: {} cm x {} cm x {} cm (WxDxH)\n", o.id, FormatFixed(size_cm.x(), 2),
                      FormatFixed(size_cm.y(), 2), FormatFixed(size_cm.z(), 2));

  std::string closest;
  if (relations) {
    for (Direction d : kAllDirections) {
      const std::optional<Neighbour>& n = (*relations)[d];
      if (!n) continue;
      if (!closest.empty()) closest += "; ";
      closest += fmt::format("{}: Obj {} ({} cm)", ToString(d), n->id, FormatFixed(kCmPerM * n->center_distance_m, 1));
    }
  }
  text += fmt::format("Obj {} closest per direction: {}\n", o.id,
                      closest.empty() ? "none (no other reconstructed object)" : closest);
  return text;
}

std::string SpatialContextText(const Scene& scene) {
  const std::vector<ObjectRelations> relations = ClosestPerDirection(scene);
  std::string text = SpatialContextHeader(scene);
  for (const SceneObject& o : scene.objects) {
    const ObjectRelations* rel = nullptr;
    for (const ObjectRelations& r : relations)
      if (r.id == o.id) rel = &r;
    text += ObjectContextText(o, rel);
  }
  return text;
}

}  // namespace spatialpin
