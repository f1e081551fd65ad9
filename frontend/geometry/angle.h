#pragma once

#include <ceres/jet.h>

#include <cmath>

namespace stripeslam {

constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to [-pi, pi). The one place in the project where angles are
// wrapped; works for double and ceres::Jet (floor is defined for both).
template <typename T>
inline T NormalizeAngle(const T& angle_radians) {
  using std::floor;
  const T two_pi(2.0 * kPi);
  return angle_radians - two_pi * floor((angle_radians + T(kPi)) / two_pi);
}

inline double DegreesToRadians(double degrees) { return degrees * kPi / 180.0; }
inline double RadiansToDegrees(double radians) { return radians * 180.0 / kPi; }

}  // namespace stripeslam
