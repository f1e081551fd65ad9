#pragma once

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

// Point-to-line between two stripe points of different submaps:
//   r = n . (p_a(pose_a, calib) - p_b(pose_b, calib)) / sigma
// with n the unit normal of the local wall line around p_b (fixed within
// one EM round). Both ends are re-projected from their raw rays.
class PointToLineResidual {
 public:
  PointToLineResidual(const StripeGeometry* geometry,
                      const StripeObservation* a,
                      const StripeObservation* b,
                      const Eigen::Vector2d& normal,
                      double sigma)
      : geometry_(geometry), a_(a), b_(b), normal_(normal), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* pose_a,
                  const T* pose_b,
                  const T* laser,
                  const T* mount,
                  const T* ground,
                  const T* odometry,
                  T* residual) const {
    Eigen::Matrix<T, 2, 1> pa, pb;
    if (!ObservationPointInWorld(
            *geometry_, *a_, pose_a, laser, mount, ground, odometry, &pa) ||
        !ObservationPointInWorld(
            *geometry_, *b_, pose_b, laser, mount, ground, odometry, &pb)) {
      return false;
    }
    residual[0] = normal_.cast<T>().dot(pa - pb) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* Create(const StripeGeometry* geometry,
                                     const StripeObservation* a,
                                     const StripeObservation* b,
                                     const Eigen::Vector2d& normal,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<PointToLineResidual,
                                           1 /* r */,
                                           3 /* pose a */,
                                           3 /* pose b */,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */,
                                           3 /* odometry */>(
        new PointToLineResidual(geometry, a, b, normal, sigma));
  }

 private:
  const StripeGeometry* geometry_;
  const StripeObservation* a_;
  const StripeObservation* b_;
  Eigen::Vector2d normal_;
  double sigma_;
};

// The same between two frames of one submap (one pose block): these pairs
// see one wall from different pan angles, which constrains the
// calibration independently of the trajectory.
class SameSubmapPointToLineResidual {
 public:
  SameSubmapPointToLineResidual(const StripeGeometry* geometry,
                                const StripeObservation* a,
                                const StripeObservation* b,
                                const Eigen::Vector2d& normal,
                                double sigma)
      : geometry_(geometry), a_(a), b_(b), normal_(normal), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* pose,
                  const T* laser,
                  const T* mount,
                  const T* ground,
                  const T* odometry,
                  T* residual) const {
    Eigen::Matrix<T, 2, 1> pa, pb;
    if (!ObservationPointInWorld(
            *geometry_, *a_, pose, laser, mount, ground, odometry, &pa) ||
        !ObservationPointInWorld(
            *geometry_, *b_, pose, laser, mount, ground, odometry, &pb)) {
      return false;
    }
    residual[0] = normal_.cast<T>().dot(pa - pb) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* Create(const StripeGeometry* geometry,
                                     const StripeObservation* a,
                                     const StripeObservation* b,
                                     const Eigen::Vector2d& normal,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<SameSubmapPointToLineResidual,
                                           1,
                                           3 /* pose */,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */,
                                           3 /* odometry */>(
        new SameSubmapPointToLineResidual(geometry, a, b, normal, sigma));
  }

 private:
  const StripeGeometry* geometry_;
  const StripeObservation* a_;
  const StripeObservation* b_;
  Eigen::Vector2d normal_;
  double sigma_;
};

// A floor hit lies on the floor: r = z_in_base(calib) / sigma. The metric
// anchor of the run: it pins the plane's offset independently of odometry.
class FloorHitResidual {
 public:
  FloorHitResidual(const StripeGeometry* geometry,
                   const StripeObservation* obs,
                   double sigma)
      : geometry_(geometry), obs_(obs), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* laser,
                  const T* mount,
                  const T* ground,
                  T* residual) const {
    Eigen::Matrix<T, 3, 1> p;
    if (!ObservationPointInBase(*geometry_, *obs_, laser, mount, ground, &p)) {
      return false;
    }
    residual[0] = p.z() / T(sigma_);
    return true;
  }

  static ceres::CostFunction* Create(const StripeGeometry* geometry,
                                     const StripeObservation* obs,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<FloorHitResidual,
                                           1,
                                           3 /* laser */,
                                           6 /* mount */,
                                           3 /* ground */>(
        new FloorHitResidual(geometry, obs, sigma));
  }

 private:
  const StripeGeometry* geometry_;
  const StripeObservation* obs_;
  double sigma_;
};

// Odometry between consecutive submap anchors, with the run's odometry
// scale s, heading drift k (rad per metre travelled) and yaw-rate gain
// correction g as variables:
//   e = [R_aᵀ(t_b - t_a) - s t_ab ;  wrap(θ_b - θ_a - (1 + g) θ_ab - k·dist)]
//   r = S e,  SᵀS = Ω (upper Cholesky factor of the information)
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
    e(0) = dt(0) - odometry[0] * T(a_from_b_.x);
    e(1) = dt(1) - odometry[0] * T(a_from_b_.y);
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
                                           3 /* odometry */>(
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
