#pragma once

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/util/json_file.h"

namespace spatialpin {

// A 4x4 rigid transform read at `at`: bottom row [0 0 0 1], orthonormal
// rotation with det +1 (tolerance 1e-4); otherwise an error naming the field.
Rigid3 RigidFromJson(const JsonAt& at);

}  // namespace spatialpin
