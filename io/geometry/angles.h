// Angles: options and reports speak degrees, the maths radians.
#pragma once

#include <numbers>

namespace ulr {

inline constexpr double kDegree = std::numbers::pi / 180.0;  // radians per degree

constexpr double Radians(double degrees) { return degrees * kDegree; }
constexpr double Degrees(double radians) { return radians / kDegree; }

}  // namespace ulr
