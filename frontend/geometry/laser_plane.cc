#include "frontend/geometry/laser_plane.h"

#include <Eigen/Geometry>

namespace stripeslam {

LaserPlaneParameterization::LaserPlaneParameterization(
    const LaserPlaned& nominal)
    : nominal_(nominal) {
  const double norm = nominal_.normal.norm();
  nominal_.normal /= norm;
  nominal_.d /= norm;
  // Any vector not parallel to n0 seeds the basis; pick the axis n0 is
  // least aligned with so the basis is well conditioned.
  Eigen::Vector3d seed = Eigen::Vector3d::UnitX();
  if (std::abs(nominal_.normal.x()) > 0.6) seed = Eigen::Vector3d::UnitY();
  e1_ = (seed - nominal_.normal * nominal_.normal.dot(seed)).normalized();
  e2_ = nominal_.normal.cross(e1_);
}

Eigen::Vector3d LaserPlaneParameterization::DeltaOf(
    const LaserPlaned& plane) const {
  Eigen::Vector3d n = plane.normal.normalized();
  double d = plane.d / plane.normal.norm();
  if (n.dot(nominal_.normal) < 0) {
    n = -n;
    d = -d;
  }
  // n = (n0 + a e1 + b e2) / |.|  =>  a = (n.e1)/(n.n0), b = (n.e2)/(n.n0).
  const double along = n.dot(nominal_.normal);
  return Eigen::Vector3d(
      n.dot(e1_) / along, n.dot(e2_) / along, d - nominal_.d);
}

}  // namespace stripeslam
