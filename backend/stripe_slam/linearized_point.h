#pragma once

#include "backend/stripe_slam/stripe_observation.h"
#include "frontend/range/triangulation_range_model.h"

#include <Eigen/Core>

#include <algorithm>

namespace stripeslam {

// Laser delta, mount and ground bias, in that order.
constexpr int kCalibrationSize = kLaserDeltaSize + kMountSize + kGroundBiasSize;

// An observation's point in `base` to first order in the calibration c
// around the values c0 of one EM round: p(c) = p0 + J (c - c0). The chain
// is then evaluated once per observation and round instead of once per
// residual, solver iteration and point of a pair; each round
// re-linearizes, and the calibration moves little within one.
struct LinearizedPoint {
  const StripeObservation* observation = nullptr;
  bool valid = false;  // false where the ray misses the laser plane
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // p0
  Eigen::Matrix<double, 3, kCalibrationSize> jacobian =
      Eigen::Matrix<double, 3, kCalibrationSize>::Zero();
  StripeCalibrationState around;  // c0
};

LinearizedPoint LinearizePoint(const StripeGeometry& geometry,
                               const StripeObservation& observation,
                               const StripeCalibrationState& around);

// p(c) for the calibration blocks as the solver holds them.
template <typename T>
Eigen::Matrix<T, 3, 1> LinearizedPointInBase(const LinearizedPoint& p,
                                             const T* laser,
                                             const T* mount,
                                             const T* ground) {
  Eigen::Matrix<T, 3, 1> out = p.point.cast<T>();
  for (int i = 0; i < kLaserDeltaSize; ++i) {
    out +=
        p.jacobian.col(i).cast<T>() * (laser[i] - T(p.around.laser_delta[i]));
  }
  for (int i = 0; i < kMountSize; ++i) {
    out += p.jacobian.col(kLaserDeltaSize + i).cast<T>() *
           (mount[i] - T(p.around.mount[i]));
  }
  for (int i = 0; i < kGroundBiasSize; ++i) {
    out += p.jacobian.col(kLaserDeltaSize + kMountSize + i).cast<T>() *
           (ground[i] - T(p.around.ground_bias[i]));
  }
  return out;
}

// The point's range in base at the round's calibration: the reference of
// the residuals' scale factor rho (kept off zero).
inline double RangeAtAssociation(const LinearizedPoint& p) {
  return std::max(p.point.head<2>().norm(), 0.05);
}

}  // namespace stripeslam
