#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Stage 7 of the context: for every object and direction label, the closest
// other object in that direction.
//
// Labels are in the world frame (x right, y away from the viewer, z up). For
// the offset d = other centre - this centre, with horizontal length
// h = |(d.x, d.y)|:
//   * above / below when |d.z| > h (the offset is more than 45 degrees from the
//     horizontal plane), by the sign of d.z;
//   * otherwise one of 8 sectors of 45 degrees of a = atan2(d.y, d.x), each
//     centred on its direction and half-open [centre - 22.5, centre + 22.5):
//     right 0, back-right 45, back 90, back-left 135, left 180 (= -180),
//     front-left -135, front -90, front-right -45 degrees
//     (front is -y, toward the viewer).
// So |d.z| == h counts as horizontal, a = 22.5 degrees is back-right and
// a = -22.5 is right. Coincident centres (d = 0) get no label.
enum class Direction {
  kLeft, kRight, kFront, kBack, kAbove, kBelow, kFrontLeft, kFrontRight, kBackLeft, kBackRight
};
inline constexpr int kDirectionCount = 10;
// The order in which the context text lists the labels.
inline constexpr std::array<Direction, kDirectionCount> kAllDirections = {
    Direction::kLeft,     Direction::kRight,     Direction::kFront,    Direction::kBack,
    Direction::kAbove,    Direction::kBelow,     Direction::kFrontLeft, Direction::kFrontRight,
    Direction::kBackLeft, Direction::kBackRight};

// "left", "right", "front", "back", "above", "below", "front-left", "front-right",
// "back-left", "back-right".
std::string ToString(Direction d);
std::optional<Direction> ClassifyDirection(const Eigen::Vector3d& offset_world);

struct Neighbour {
  int id = 0;
  double center_distance_m = 0;
  double surface_gap_m = 0;  // BoxSurfaceGap of the two OBBs
};

struct ObjectRelations {
  int id = 0;
  std::array<std::optional<Neighbour>, kDirectionCount> closest;  // indexed by Direction
  const std::optional<Neighbour>& operator[](Direction d) const { return closest[static_cast<int>(d)]; }
};

// One entry per ok object, in scene order; failed objects are neither subjects
// nor neighbours. Closest = smallest centre distance; ties go to the lower id.
std::vector<ObjectRelations> ClosestPerDirection(const Scene& scene);

// Euclidean distance between two solid oriented boxes (centre + rotation from
// world_from_box, full extents size_m along the box axes); 0 when they touch
// or overlap. Overlap is decided exactly by the separating-axis test (the 15
// face and edge-pair axes). Otherwise the distance comes from alternating
// projections between the boxes (projection onto a box = clamping in its
// frame), which converge to a closest pair; stopped when a step moves less
// than 1e-7 m or after 1000 steps, so the result can exceed the true distance
// by about that much (more for nearly parallel faces approached slowly).
double BoxSurfaceGap(const Rigid3& world_from_a, const Eigen::Vector3d& size_a, const Rigid3& world_from_b,
                     const Eigen::Vector3d& size_b);

}  // namespace spatialpin
