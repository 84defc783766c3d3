#pragma once

#include <string>

#include <Eigen/Core>

#include "spatialpin/scene/relations.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// The spatial-context paragraph the VLM reads (paper, "Objects and Spatial
// Context Understanding"). Centimetres at this text boundary; the Scene holds
// metres. Per ok object, three lines:
//   Obj 1 (mug) spatial context: 3D center: [7.0, 100.0, 9.0] cm; X-axis (right): [0.9529, -0.2456, 0.1779]; Y-axis (back): [...]; Z-axis (up): [...]
//   Obj 1 size: 13.54 cm x 9.37 cm x 9.50 cm (WxDxH)
//   Obj 1 closest per direction: left: Obj 0 (12.3 cm); right: Obj 2 (20.1 cm)
// (closest distances are centre to centre; labels as in relations.h, in
// kAllDirections order, only those with a neighbour). A failed object gets
//   Obj 3 (plate) could not be reconstructed: <reason>
// Objects come in scene order.
std::string SpatialContextText(const Scene& scene);

// The paragraph before the objects: the coordinate system and what the
// object lines mean.
std::string SpatialContextHeader(const Scene& scene);

// The three lines (or the one failure line) of one object; `relations` may be
// null for a failed object.
std::string ObjectContextText(const SceneObject& object, const ObjectRelations* relations);

// `v` with `decimals` digits after the point, never "-0.0" (a value that
// rounds to zero prints unsigned) and never in exponent notation.
std::string FormatFixed(double v, int decimals);

// A length in metres as centimetres with one decimal: "12.3 cm".
std::string FormatCm(double m);

// The world direction an axis points to most: "right"/"left" (±x),
// "back"/"front" (±y), "up"/"down" (±z); ties go to x, then y.
std::string AxisDirectionWord(const Eigen::Vector3d& axis_world);

}  // namespace spatialpin
