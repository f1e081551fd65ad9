#pragma once

#include "frontend/geometry/se2.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace stripeslam {

// The motion of `base` between two times: the pose at t1 in the frame of
// the pose at t0, and its 3x3 covariance (x [m], y [m], theta [rad]).
struct RelativeMotion {
  SE2d mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// Odometry between any two times of a run (t1 < t0 gives the inverse).
class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual std::string Name() const = 0;
  virtual RelativeMotion MotionBetween(int64_t t0_ns, int64_t t1_ns) const = 0;
};

// Composes a relative motion with the next one, propagating both
// covariances to first order: a_from_c = a_from_b * b_from_c.
RelativeMotion Compose(const RelativeMotion& a_from_b,
                       const RelativeMotion& b_from_c);

// The reverse motion (the pose at t0 in the frame at t1) with its
// covariance.
RelativeMotion Invert(const RelativeMotion& motion);

}  // namespace stripeslam
