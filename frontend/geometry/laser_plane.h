#pragma once

#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>

#include <cmath>

namespace stripeslam {

// The plane of a line laser, n . X + d = 0 with |n| = 1, X in metres in the
// frame the plane is given in (cam0 or body).
template <typename T>
struct LaserPlane {
  Eigen::Matrix<T, 3, 1> normal = Eigen::Matrix<T, 3, 1>::UnitY();
  T d{0};

  // The point where the ray t * direction (t > 0, from the frame's origin)
  // meets the plane, as the ray parameter t; <= 0 or non-finite means the
  // ray misses the plane (parallel, or behind the origin).
  T RayParameter(const Eigen::Matrix<T, 3, 1>& direction) const {
    return -d / normal.dot(direction);
  }

  // Signed distance of a point from the plane.
  T Distance(const Eigen::Matrix<T, 3, 1>& point) const {
    return normal.dot(point) + d;
  }

  template <typename U>
  LaserPlane<U> cast() const {
    LaserPlane<U> p;
    p.normal = normal.template cast<U>();
    p.d = U(d);
    return p;
  }
};

using LaserPlaned = LaserPlane<double>;

// The plane given in frame a, expressed in frame b.
template <typename T>
LaserPlane<T> TransformPlane(const Rigid3<T>& b_from_a,
                             const LaserPlane<T>& plane_in_a) {
  LaserPlane<T> plane_in_b;
  plane_in_b.normal = b_from_a.rotation * plane_in_a.normal;
  plane_in_b.d = plane_in_a.d - plane_in_b.normal.dot(b_from_a.translation);
  return plane_in_b;
}

// Three-parameter perturbation of a nominal plane for optimization:
//   n = normalize(n0 + a e1 + b e2),  d = d0 + delta_d
// with (e1, e2) a fixed orthonormal basis of the plane of directions
// perpendicular to n0. For small (a, b) they are tilts in radians.
class LaserPlaneParameterization {
 public:
  LaserPlaneParameterization() = default;
  explicit LaserPlaneParameterization(const LaserPlaned& nominal);

  const LaserPlaned& nominal() const { return nominal_; }
  const Eigen::Vector3d& tilt_axis_a() const { return e1_; }
  const Eigen::Vector3d& tilt_axis_b() const { return e2_; }

  // delta = [a, b, delta_d].
  template <typename T>
  LaserPlane<T> Apply(const T* delta) const {
    LaserPlane<T> plane;
    const Eigen::Matrix<T, 3, 1> n = nominal_.normal.cast<T>() +
                                     e1_.cast<T>() * delta[0] +
                                     e2_.cast<T>() * delta[1];
    plane.normal = n / n.norm();
    plane.d = T(nominal_.d) + delta[2];
    return plane;
  }

  // The delta that maps the nominal plane onto `plane` (up to sign of n).
  Eigen::Vector3d DeltaOf(const LaserPlaned& plane) const;

 private:
  LaserPlaned nominal_;
  Eigen::Vector3d e1_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2_ = Eigen::Vector3d::UnitZ();
};

}  // namespace stripeslam
