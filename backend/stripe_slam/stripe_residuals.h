#pragma once

#include "backend/stripe_slam/linearized_point.h"
#include "backend/stripe_slam/stripe_observation.h"
#include "frontend/geometry/angle.h"

#include <Eigen/Core>
#include <ceres/autodiff_cost_function.h>

namespace stripeslam {

// Parameter blocks of the stripe problem:
//   pose      [x, y, theta]       world_from_anchor of a submap
//   laser     [a, b, delta_d]     LaserPlaneParameterization delta
//   mount     [roll, pitch, yaw, x, y, z]  cam0_nominal_from_cam0_true
//   ground    [height, pitch, roll]        reported minus true
//   odometry  [scale, heading_drift_rad_per_m, yaw_gain_correction]

// Point-to-line between two stripe points:
//   r = n . (p_a(pose_a, calib) - p_b(pose_b, calib)) / (sigma * rho)
// with n the unit normal of the local wall line around p_b (fixed within
// one EM round), the points linearized in the calibration for the round
// (linearized_point.h) and rho = |p_a| / |p_a at the association| in base.
// A point's error grows with its range (sigma_Z ~ Z^2 / (f b)), so rho
// keeps the residual scale-free: shrinking the whole run (plane offset,
// body height and odometry scale together) must not lower the cost, or the
// many point residuals would collapse the scale against its priors.
template <typename T>
void PointToLineValue(const LinearizedPoint& a,
                      const LinearizedPoint& b,
                      const T* pose_a,
                      const T* pose_b,
                      const T* laser,
                      const T* mount,
                      const T* ground,
                      const T* odometry,
                      const Eigen::Vector2d& normal,
                      double sigma,
                      T* residual) {
  const Eigen::Matrix<T, 2, 1> xy_a =
      LinearizedPointInBase(a, laser, mount, ground).template head<2>();
  const Eigen::Matrix<T, 2, 1> xy_b =
      LinearizedPointInBase(b, laser, mount, ground).template head<2>();
  const Eigen::Matrix<T, 2, 1> pa =
      BaseToWorld(*a.observation, pose_a, odometry, xy_a);
  const Eigen::Matrix<T, 2, 1> pb =
      BaseToWorld(*b.observation, pose_b, odometry, xy_b);
  const T rho = xy_a.norm() / T(RangeAtAssociation(a));
  residual[0] = normal.cast<T>().dot(pa - pb) / (T(sigma) * rho);
}

// Between points of different keyframes (two pose blocks).
class PointToLineResidual {
 public:
  PointToLineResidual(const LinearizedPoint* a,
                      const LinearizedPoint* b,
                      const Eigen::Vector2d& normal,
                      double sigma)
      : a_(a), b_(b), normal_(normal), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* pose_a,
                  const T* pose_b,
                  const T* laser,
                  const T* mount,
                  const T* ground,
                  const T* odometry,
                  T* residual) const {
    PointToLineValue(*a_,
                     *b_,
                     pose_a,
                     pose_b,
                     laser,
                     mount,
                     ground,
                     odometry,
                     normal_,
                     sigma_,
                     residual);
    return true;
  }

  static ceres::CostFunction* Create(const LinearizedPoint* a,
                                     const LinearizedPoint* b,
                                     const Eigen::Vector2d& normal,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<PointToLineResidual,
                                           1 /* r */,
                                           3 /* pose a */,
                                           3 /* pose b */,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */,
                                           kOdometrySize /* odometry */>(
        new PointToLineResidual(a, b, normal, sigma));
  }

 private:
  const LinearizedPoint* a_;
  const LinearizedPoint* b_;
  Eigen::Vector2d normal_;
  double sigma_;
};

// Between two frames of one keyframe (one pose block; Ceres forbids
// passing a block twice): these pairs see one wall from different pan
// angles, which constrains the calibration independently of the
// trajectory.
class SameKeyframePointToLineResidual {
 public:
  SameKeyframePointToLineResidual(const LinearizedPoint* a,
                                  const LinearizedPoint* b,
                                  const Eigen::Vector2d& normal,
                                  double sigma)
      : a_(a), b_(b), normal_(normal), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* pose,
                  const T* laser,
                  const T* mount,
                  const T* ground,
                  const T* odometry,
                  T* residual) const {
    PointToLineValue(*a_,
                     *b_,
                     pose,
                     pose,
                     laser,
                     mount,
                     ground,
                     odometry,
                     normal_,
                     sigma_,
                     residual);
    return true;
  }

  static ceres::CostFunction* Create(const LinearizedPoint* a,
                                     const LinearizedPoint* b,
                                     const Eigen::Vector2d& normal,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<SameKeyframePointToLineResidual,
                                           1,
                                           3 /* pose */,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */,
                                           kOdometrySize /* odometry */>(
        new SameKeyframePointToLineResidual(a, b, normal, sigma));
  }

 private:
  const LinearizedPoint* a_;
  const LinearizedPoint* b_;
  Eigen::Vector2d normal_;
  double sigma_;
};

// A floor hit lies on the floor: r = z_in_base(calib) / (sigma rho), rho
// as for the point-to-line residual. It pins the plane relative to the
// camera's height above the floor, independently of odometry.
class FloorHitResidual {
 public:
  FloorHitResidual(const LinearizedPoint* point, double sigma)
      : point_(point), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* laser,
                  const T* mount,
                  const T* ground,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> p =
        LinearizedPointInBase(*point_, laser, mount, ground);
    const T rho = p.template head<2>().norm() / T(RangeAtAssociation(*point_));
    residual[0] = p.z() / (T(sigma_) * rho);
    return true;
  }

  static ceres::CostFunction* Create(const LinearizedPoint* point,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<FloorHitResidual,
                                           1,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */>(
        new FloorHitResidual(point, sigma));
  }

 private:
  const LinearizedPoint* point_;
  double sigma_;
};

// Odometry between consecutive keyframes, with the run's odometry block
// (s, k, g, l; stripe_observation.h) as variables:
//   e = [R_aᵀ(t_b - t_a) / s - t_ab - [0, l dist] ;
//        wrap(θ_b - θ_a - (1 + g) θ_ab - k dist)]
//   r = S e,  SᵀS = Ω (upper Cholesky factor of the information)
// The translation is compared at the odometry's scale: like the point
// residuals, e is then unchanged when the whole run (poses, s, plane
// offset, body height) is scaled, so the priors alone fix the scale. With
// s t_ab instead, shrinking the run shrinks every odometry residual, and
// hundreds of them outvote the scale priors.
class OdometryResidual {
 public:
  OdometryResidual(const SE2d& a_from_b,
                   double distance_m,
                   const Eigen::Matrix3d& sqrt_information)
      : a_from_b_(a_from_b),
        distance_m_(distance_m),
        sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* pose_a,
                  const T* pose_b,
                  const T* odometry,
                  T* residual) const {
    const SE2<T> a(pose_a[0], pose_a[1], pose_a[2]);
    const SE2<T> b(pose_b[0], pose_b[1], pose_b[2]);
    const Eigen::Matrix<T, 2, 1> dt =
        a.rotation().transpose() * (b.translation() - a.translation());
    Eigen::Matrix<T, 3, 1> e;
    e(0) = dt(0) / odometry[0] - T(a_from_b_.x);
    e(1) = dt(1) / odometry[0] - T(a_from_b_.y) - odometry[3] * T(distance_m_);
    e(2) = NormalizeAngle(pose_b[2] - pose_a[2] -
                          (T(1) + odometry[2]) * T(a_from_b_.theta) -
                          odometry[1] * T(distance_m_));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* Create(const SE2d& a_from_b,
                                     double distance_m,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<OdometryResidual,
                                           3,
                                           3 /* pose a */,
                                           3 /* pose b */,
                                           kOdometrySize /* odometry */>(
        new OdometryResidual(a_from_b, distance_m, sqrt_information));
  }

 private:
  SE2d a_from_b_;
  double distance_m_;
  Eigen::Matrix3d sqrt_information_;
};

// A relative-pose constraint between anchors (a loop closure):
//   e = [R_aᵀ(t_b - t_a) - t_ab ; wrap(θ_b - θ_a - θ_ab)],  r = S e.
class RelativePoseResidual {
 public:
  RelativePoseResidual(const SE2d& a_from_b,
                       const Eigen::Matrix3d& sqrt_information)
      : a_from_b_(a_from_b), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* pose_a, const T* pose_b, T* residual) const {
    const SE2<T> a(pose_a[0], pose_a[1], pose_a[2]);
    const SE2<T> b(pose_b[0], pose_b[1], pose_b[2]);
    const Eigen::Matrix<T, 2, 1> dt =
        a.rotation().transpose() * (b.translation() - a.translation());
    Eigen::Matrix<T, 3, 1> e(
        dt(0) - T(a_from_b_.x),
        dt(1) - T(a_from_b_.y),
        NormalizeAngle(pose_b[2] - pose_a[2] - T(a_from_b_.theta)));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* Create(const SE2d& a_from_b,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<RelativePoseResidual, 3, 3, 3>(
        new RelativePoseResidual(a_from_b, sqrt_information));
  }

 private:
  SE2d a_from_b_;
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace stripeslam
