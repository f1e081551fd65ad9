#include "frontend/geometry/pinhole_camera.h"

#include <Eigen/LU>
#include <ceres/jet.h>

#include <cmath>

namespace stripeslam {

std::optional<Eigen::Vector2d> PinholeCamera::Unproject(
    const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  Eigen::Vector2d xy = target;  // the undistorted guess
  using Jet = ceres::Jet<double, 2>;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Matrix<Jet, 2, 1> xy_jet(Jet(xy.x(), 0), Jet(xy.y(), 1));
    const Eigen::Matrix<Jet, 2, 1> d = Distort(xy_jet);
    const Eigen::Vector2d error(d(0).a - target.x(), d(1).a - target.y());
    Eigen::Matrix2d jacobian;
    jacobian.row(0) = d(0).v.transpose();
    jacobian.row(1) = d(1).v.transpose();
    if (std::abs(jacobian.determinant()) < 1e-9) return std::nullopt;
    const Eigen::Vector2d step = jacobian.inverse() * error;
    xy -= step;
    if (step.squaredNorm() < 1e-24) break;
  }
  const Eigen::Vector2d check = Distort<double>(xy);
  if ((check - target).norm() > 1e-8 || !xy.allFinite()) return std::nullopt;
  return xy;
}

std::optional<Eigen::Vector3d> PinholeCamera::PixelRay(
    const Eigen::Vector2d& pixel) const {
  const auto xy = Unproject(pixel);
  if (!xy) return std::nullopt;
  return Eigen::Vector3d(xy->x(), xy->y(), 1.0).normalized();
}

PinholeCamera PinholeCamera::Scaled(int new_width, int new_height) const {
  PinholeCamera scaled = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  scaled.width = new_width;
  scaled.height = new_height;
  scaled.fx *= sx;
  scaled.fy *= sy;
  // Pixel centres: continuous coordinate c maps to (c + 0.5) s - 0.5.
  scaled.cx = (cx + 0.5) * sx - 0.5;
  scaled.cy = (cy + 0.5) * sy - 0.5;
  return scaled;
}

}  // namespace stripeslam
