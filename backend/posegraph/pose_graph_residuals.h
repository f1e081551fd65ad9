#pragma once

#include "frontend/geometry/angle.h"
#include "frontend/geometry/se2.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>

#include <cmath>

namespace stripeslam {

// The upper-triangular S with S^T S = information (S = L^T of the Cholesky
// factor L L^T), so that ||S e||^2 = e^T information e.
inline Eigen::Matrix3d UpperSqrtInformation(
    const Eigen::Matrix3d& information) {
  return information.llt().matrixU();
}

// The pose-graph error of one edge with the measured pose of j in i,
// world_from_i = (t_i, theta_i), world_from_j = (t_j, theta_j):
//   e = [ R_i^T (t_j - t_i) - t_ij ;  wrap(theta_j - theta_i - theta_ij) ].
template <typename T>
Eigen::Matrix<T, 3, 1> RelativePoseError(const T* pose_i,
                                         const T* pose_j,
                                         const SE2d& measurement_j_in_i) {
  using std::cos;
  using std::sin;
  const T c = cos(pose_i[2]), s = sin(pose_i[2]);
  const T dx = pose_j[0] - pose_i[0];
  const T dy = pose_j[1] - pose_i[1];
  Eigen::Matrix<T, 3, 1> e;
  e(0) = c * dx + s * dy - T(measurement_j_in_i.x);
  e(1) = -s * dx + c * dy - T(measurement_j_in_i.y);
  e(2) = NormalizeAngle(pose_j[2] - pose_i[2] - T(measurement_j_in_i.theta));
  return e;
}

// The chi2 residual of an edge: r = S e, S the upper Cholesky factor of the
// information (S^T S = information), e = RelativePoseError. Ceres minimises
// 0.5 ||r||^2, so the chi2 e^T information e is twice the Ceres cost.
class RelativePoseChi2Residual {
 public:
  RelativePoseChi2Residual(const SE2d& measurement_j_in_i,
                           const Eigen::Matrix3d& information)
      : measurement_j_in_i_(measurement_j_in_i),
        sqrt_information_(UpperSqrtInformation(information)) {}

  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const Eigen::Matrix<T, 3, 1> e =
        RelativePoseError(pose_i, pose_j, measurement_j_in_i_);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* Create(const SE2d& measurement_j_in_i,
                                     const Eigen::Matrix3d& information) {
    return new ceres::AutoDiffCostFunction<RelativePoseChi2Residual, 3, 3, 3>(
        new RelativePoseChi2Residual(measurement_j_in_i, information));
  }

 private:
  SE2d measurement_j_in_i_;
  Eigen::Matrix3d sqrt_information_;
};

// SE-Sync's chordal objective for one edge (Rosen et al. 2019), no 1/2:
//   f_ij = kappa ||R_j - R_i R_ij||_F^2 + tau ||t_j - t_i - R_i t_ij||^2
// with kappa = information(2,2) and tau = 2 / trace(inv(information_xy)).
// Residuals: sqrt(kappa) times the four entries of R_j - R_i R_ij, then
// sqrt(tau) (t_j - t_i - R_i t_ij); f_ij is twice the Ceres cost.
class RelativePoseChordalResidual {
 public:
  RelativePoseChordalResidual(const SE2d& measurement_j_in_i,
                              const Eigen::Matrix3d& information)
      : measurement_j_in_i_(measurement_j_in_i),
        sqrt_kappa_(std::sqrt(Kappa(information))),
        sqrt_tau_(std::sqrt(Tau(information))) {}

  static double Kappa(const Eigen::Matrix3d& information) {
    return information(2, 2);
  }
  static double Tau(const Eigen::Matrix3d& information) {
    return 2.0 / information.topLeftCorner<2, 2>().inverse().trace();
  }

  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    using std::cos;
    using std::sin;
    const T ci = cos(pose_i[2]), si = sin(pose_i[2]);
    const T cj = cos(pose_j[2]), sj = sin(pose_j[2]);
    // R_i R_ij is the rotation by theta_i + theta_ij.
    const T a = pose_i[2] + T(measurement_j_in_i_.theta);
    const T ca = cos(a), sa = sin(a);
    const T k(sqrt_kappa_);
    residual[0] = k * (cj - ca);   // (0, 0)
    residual[1] = k * (-sj + sa);  // (0, 1)
    residual[2] = k * (sj - sa);   // (1, 0)
    residual[3] = k * (cj - ca);   // (1, 1)
    const T tx = T(measurement_j_in_i_.x), ty = T(measurement_j_in_i_.y);
    const T t(sqrt_tau_);
    residual[4] = t * (pose_j[0] - pose_i[0] - (ci * tx - si * ty));
    residual[5] = t * (pose_j[1] - pose_i[1] - (si * tx + ci * ty));
    return true;
  }

  static ceres::CostFunction* Create(const SE2d& measurement_j_in_i,
                                     const Eigen::Matrix3d& information) {
    return new ceres::
        AutoDiffCostFunction<RelativePoseChordalResidual, 6, 3, 3>(
            new RelativePoseChordalResidual(measurement_j_in_i, information));
  }

 private:
  SE2d measurement_j_in_i_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

// The manifold of a pose block [x, y, theta]: Euclidean in x and y, the
// angle wrapped so theta stays in [-pi, pi) through every update.
class Pose2Manifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x,
            const double* delta,
            double* x_plus_delta) const override {
    x_plus_delta[0] = x[0] + delta[0];
    x_plus_delta[1] = x[1] + delta[1];
    x_plus_delta[2] = NormalizeAngle(x[2] + delta[2]);
    return true;
  }
  bool PlusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian)
        .setIdentity();
    return true;
  }
  bool Minus(const double* y,
             const double* x,
             double* y_minus_x) const override {
    y_minus_x[0] = y[0] - x[0];
    y_minus_x[1] = y[1] - x[1];
    y_minus_x[2] = NormalizeAngle(y[2] - x[2]);
    return true;
  }
  bool MinusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian)
        .setIdentity();
    return true;
  }
};

}  // namespace stripeslam
