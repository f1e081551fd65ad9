#pragma once

#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>

#include <cmath>

namespace stripeslam {

// Where a ray from a camera at floor_from_camera meets the floor, z = 0 of
// the floor frame (z up). False when the ray points at or above the
// horizon, or the camera is not above the floor. Templated for ceres::Jet:
// a floor feature's point moves with the camera's calibration.
template <typename T>
bool RayOnFloor(const Rigid3<T>& floor_from_camera,
                const Eigen::Matrix<T, 3, 1>& ray_in_camera,
                Eigen::Matrix<T, 3, 1>* point_in_floor) {
  using std::isfinite;
  const Eigen::Matrix<T, 3, 1> direction =
      floor_from_camera.rotation * ray_in_camera;
  if (!(direction(2) < T(-1e-6))) return false;
  const T t = -floor_from_camera.translation(2) / direction(2);
  if (!(t > T(0)) || !isfinite(t)) return false;
  *point_in_floor = floor_from_camera.translation + direction * t;
  return true;
}

}  // namespace stripeslam
