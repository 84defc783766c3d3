#pragma once
// Unit factors for the text boundary (cm and degrees there, metres and
// radians inside), one definition for the whole library.

#include <numbers>

namespace spatialpin {

inline constexpr double kDeg = std::numbers::pi / 180.0;       // radians per degree: 30 * kDeg
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  // degrees per radian
inline constexpr double kCmPerM = 100.0;

}  // namespace spatialpin
