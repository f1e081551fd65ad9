#pragma once

#include "frontend/geometry/rigid3.h"
#include "frontend/geometry/se2.h"

namespace stripeslam {

// A planar pose as a 3D motion: the rotation about z by theta, the
// translation (x, y, 0). Templated for ceres::Jet.
template <typename T>
Rigid3<T> Lift(const SE2<T>& pose) {
  return Rigid3<T>(
      AxisAngleRotation<T>(Eigen::Matrix<T, 3, 1>::UnitZ(), pose.theta),
      Eigen::Matrix<T, 3, 1>(pose.x, pose.y, T(0)));
}

}  // namespace stripeslam
