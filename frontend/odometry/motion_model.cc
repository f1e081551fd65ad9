#include "frontend/odometry/motion_model.h"

#include <cmath>

namespace stripeslam {

RelativeMotion Compose(const RelativeMotion& a_from_b,
                       const RelativeMotion& b_from_c) {
  const SE2d& p = a_from_b.mean;
  const SE2d& d = b_from_c.mean;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  // x' = x + c dx - s dy, y' = y + s dx + c dy, theta' = theta + dtheta.
  Eigen::Matrix3d j_first;
  j_first << 1, 0, -s * d.x - c * d.y,  //
      0, 1, c * d.x - s * d.y,          //
      0, 0, 1;
  Eigen::Matrix3d j_second;
  j_second << c, -s, 0,  //
      s, c, 0,           //
      0, 0, 1;
  RelativeMotion out;
  out.mean = p * d;
  out.covariance = j_first * a_from_b.covariance * j_first.transpose() +
                   j_second * b_from_c.covariance * j_second.transpose();
  return out;
}

RelativeMotion Invert(const RelativeMotion& motion) {
  const SE2d& p = motion.mean;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  // inverse = (-c x - s y, s x - c y, -theta).
  Eigen::Matrix3d j;
  j << -c, -s, s * p.x - c * p.y,  //
      s, -c, c * p.x + s * p.y,    //
      0, 0, -1;
  RelativeMotion out;
  out.mean = p.inverse();
  out.covariance = j * motion.covariance * j.transpose();
  return out;
}

}  // namespace stripeslam
