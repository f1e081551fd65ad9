#include "calibration/laser_refinement.h"

#include "frontend/util/median.h"

#include <Eigen/Geometry>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>

namespace stripeslam {
namespace {

// A board pose as ceres parameters: [angle-axis (3), translation (3)] of
// cam0_from_board.
template <typename T>
Eigen::Matrix<T, 3, 1> BoardToCamera(const T* pose,
                                     const Eigen::Matrix<T, 3, 1>& p) {
  Eigen::Matrix<T, 3, 1> out;
  ceres::AngleAxisRotatePoint(pose, p.data(), out.data());
  return out + Eigen::Matrix<T, 3, 1>(pose[3], pose[4], pose[5]);
}

// Corner reprojection, in units of the corner noise:
//   r = (project(cam_from_board * X_board) - u_observed) / sigma
struct CornerResidual {
  CornerResidual(const PinholeCamera& camera,
                 const Eigen::Vector3d& corner_in_board,
                 const Eigen::Vector2d& pixel,
                 double sigma_px)
      : camera_(camera),
        corner_(corner_in_board),
        pixel_(pixel),
        sigma_(sigma_px) {}

  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p =
        BoardToCamera(pose, Eigen::Matrix<T, 3, 1>(corner_.cast<T>()));
    if (!(p(2) > T(0))) return false;
    const Eigen::Matrix<T, 2, 1> uv = camera_.Project(p);
    residual[0] = (uv(0) - T(pixel_.x())) / T(sigma_);
    residual[1] = (uv(1) - T(pixel_.y())) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* Create(const PinholeCamera& camera,
                                     const Eigen::Vector3d& corner_in_board,
                                     const Eigen::Vector2d& pixel,
                                     double sigma_px) {
    return new ceres::AutoDiffCostFunction<CornerResidual, 2, 6>(
        new CornerResidual(camera, corner_in_board, pixel, sigma_px));
  }

 private:
  PinholeCamera camera_;
  Eigen::Vector3d corner_;
  Eigen::Vector2d pixel_;
  double sigma_;
};

// Stripe pixel against the plane-board line, in units of the stripe noise.
// With the board plane (n_B, X . n_B = n_B . t) and the laser plane
// (n_L, d_L): X_B = ray * (n_B . t) / (n_B . ray) is where the pixel's ray
// meets the board; P0 = X_B - (n_L . X_B + d_L) / |m|^2 m, with
// m = n_L - (n_L . n_B) n_B, is the nearest point of the board on the
// laser plane (on the line L = laser ∩ board); P1 = P0 + 1 cm along L.
// With l = unit(project(P1) - project(P0)), its normal n = (l_y, -l_x) and
// e the image axis the stripe centre was measured along (its column or
// row), the signed distance of the pixel from the projected line over that
// distance's std: a centre error along e of std sigma moves the pixel
// across the line by sigma |n . e| (and along the line, which costs
// nothing):
//   r = ((u_observed - project(P0)) . n) / (sigma |n . e|)
struct StripeResidual {
  StripeResidual(const PinholeCamera& camera,
                 const LaserPlaneParameterization& plane,
                 const Eigen::Vector2d& pixel,
                 const Eigen::Vector3d& ray,
                 const Eigen::Vector2d& search_axis,
                 double sigma_px)
      : camera_(camera),
        plane_(plane),
        pixel_(pixel),
        ray_(ray),
        axis_(search_axis),
        sigma_(sigma_px) {}

  template <typename T>
  bool operator()(const T* const pose,
                  const T* const plane_delta,
                  T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const LaserPlane<T> laser = plane_.Apply(plane_delta);
    Vec3 n_board;
    const Vec3 z(T(0), T(0), T(1));
    ceres::AngleAxisRotatePoint(pose, z.data(), n_board.data());
    const Vec3 t(pose[3], pose[4], pose[5]);
    const Vec3 ray = ray_.cast<T>();
    const T along = n_board.dot(ray);
    if (ceres::abs(along) < T(1e-9)) return false;
    const Vec3 x_board = ray * (n_board.dot(t) / along);
    const Vec3 m = laser.normal - laser.normal.dot(n_board) * n_board;
    const T m2 = m.squaredNorm();
    if (m2 < T(1e-12)) return false;  // laser plane parallel to the board
    const Vec3 p0 = x_board - (laser.Distance(x_board) / m2) * m;
    const Vec3 direction = laser.normal.cross(n_board);
    const Vec3 p1 = p0 + direction * (T(0.01) / direction.norm());
    if (!(p0(2) > T(0)) || !(p1(2) > T(0))) return false;
    const Eigen::Matrix<T, 2, 1> u0 = camera_.Project(p0);
    const Eigen::Matrix<T, 2, 1> u1 = camera_.Project(p1);
    Eigen::Matrix<T, 2, 1> line = u1 - u0;
    const T length = line.norm();
    if (!(length > T(1e-9))) return false;
    line /= length;
    const Eigen::Matrix<T, 2, 1> offset = pixel_.cast<T>() - u0;
    // Cross-sections are never more than 45 degrees off the stripe's
    // normal: |n . e| >= 0.7 (floored for a line that moved far).
    const T across =
        ceres::abs(line(1) * T(axis_.x()) - line(0) * T(axis_.y()));
    const T scale = across > T(0.5) ? across : T(0.5);
    residual[0] =
        (offset(0) * line(1) - offset(1) * line(0)) / (T(sigma_) * scale);
    return true;
  }

  static ceres::CostFunction* Create(const PinholeCamera& camera,
                                     const LaserPlaneParameterization& plane,
                                     const Eigen::Vector2d& pixel,
                                     const Eigen::Vector3d& ray,
                                     const Eigen::Vector2d& search_axis,
                                     double sigma_px) {
    return new ceres::AutoDiffCostFunction<StripeResidual, 1, 6, 3>(
        new StripeResidual(camera, plane, pixel, ray, search_axis, sigma_px));
  }

 private:
  PinholeCamera camera_;
  LaserPlaneParameterization plane_;
  Eigen::Vector2d pixel_;
  Eigen::Vector3d ray_;
  Eigen::Vector2d axis_;
  double sigma_;
};

struct Solved {
  double corner_rms = 0, stripe_rms = 0, stripe_normalised_rms = 1;
  bool converged = false;
  std::optional<Eigen::Matrix3d> covariance;
};

Solved Solve(const PinholeCamera& camera,
             const LaserPlaneParameterization& parameterization,
             std::vector<std::array<double, 6>>* poses,
             double* delta,
             const std::vector<LaserRefinementView>& views,
             double corner_sigma,
             const std::vector<std::vector<double>>& stripe_sigmas,
             bool covariance) {
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> corner_ids, stripe_ids;
  std::vector<double> stripe_block_sigmas;
  for (size_t i = 0; i < views.size(); ++i) {
    double* pose = (*poses)[i].data();
    const LaserRefinementView& view = views[i];
    for (size_t k = 0; k < view.corner_pixels.size(); ++k) {
      corner_ids.push_back(problem.AddResidualBlock(
          CornerResidual::Create(camera,
                                 view.corners_in_board[k],
                                 view.corner_pixels[k],
                                 corner_sigma),
          nullptr,
          pose));
    }
    for (size_t k = 0; k < view.stripe_pixels.size(); ++k) {
      const Eigen::Vector2d& pixel = view.stripe_pixels[k];
      const auto ray = camera.PixelRay(pixel);
      if (!ray) continue;
      const double sigma = stripe_sigmas[i][k];
      stripe_ids.push_back(problem.AddResidualBlock(
          StripeResidual::Create(
              camera, parameterization, pixel, *ray, view.search_axis, sigma),
          new ceres::HuberLoss(3.0),
          pose,
          delta));
      stripe_block_sigmas.push_back(sigma);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_SCHUR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-10;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  Solved solved;
  solved.converged = summary.termination_type == ceres::CONVERGENCE;
  // RMS of the residuals; `sigmas` per residual turns them back into
  // pixels (empty: normalised).
  auto rms = [&](const std::vector<ceres::ResidualBlockId>& ids,
                 const std::vector<double>& sigmas) {
    if (ids.empty()) return 0.0;
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.residual_blocks = ids;
    evaluate.apply_loss_function = false;
    std::vector<double> residuals;
    problem.Evaluate(evaluate, nullptr, &residuals, nullptr, nullptr);
    double sum = 0;
    for (size_t k = 0; k < residuals.size(); ++k) {
      const double r = residuals[k] * (sigmas.empty() ? 1.0 : sigmas[k]);
      sum += r * r;
    }
    return std::sqrt(sum / residuals.size());
  };
  // Corner residuals are 2D: the RMS per axis. Stripe residuals in pixels
  // along the search axis, and normalised (the noise scale).
  solved.corner_rms = corner_sigma * rms(corner_ids, {});
  solved.stripe_rms = rms(stripe_ids, stripe_block_sigmas);
  solved.stripe_normalised_rms = rms(stripe_ids, {});
  if (covariance) {
    ceres::Covariance::Options cov_options;
    // SPARSE_QR, not DENSE_SVD: Debian's libceres instantiates Eigen's
    // BDCSVD with other alignment settings than ours, which ASan reports as
    // a bad free. The priors keep the Jacobian full rank.
    cov_options.algorithm_type = ceres::SPARSE_QR;
    cov_options.min_reciprocal_condition_number = 1e-12;
    ceres::Covariance cov(cov_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {delta, delta}};
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix3d c;
      cov.GetCovarianceBlock(delta, delta, c.data());
      if (c.allFinite()) solved.covariance = c;
    }
  }
  return solved;
}

}  // namespace

LaserRefinementResult RefineLaserPlane(const PinholeCamera& camera,
                                       const LaserPlaned& initial_plane,
                                       std::vector<LaserRefinementView>* views,
                                       bool weighted) {
  const LaserPlaneParameterization parameterization(initial_plane);
  std::vector<std::array<double, 6>> poses(views->size());
  for (size_t i = 0; i < views->size(); ++i) {
    const Rigid3d& pose = (*views)[i].cam_from_board;
    ceres::RotationMatrixToAngleAxis(
        ceres::ColumnMajorAdapter3x3(pose.rotation.data()), poses[i].data());
    for (int k = 0; k < 3; ++k) poses[i][3 + k] = pose.translation(k);
  }
  double delta[3] = {0, 0, 0};
  // Relative stripe weights from the profile fits' centre std, kept
  // within [0.5, 3] x their median (a fit's own std is optimistic for a
  // few samples and blind to the pattern's edges).
  std::vector<double> all;
  for (const LaserRefinementView& view : *views) {
    all.insert(all.end(), view.stripe_std_px.begin(), view.stripe_std_px.end());
  }
  double median = 0.1;
  if (!all.empty()) {
    const double middle = UpperMedianInPlace(&all);
    if (middle > 0) median = middle;
  }
  std::vector<std::vector<double>> relative(views->size());
  for (size_t i = 0; i < views->size(); ++i) {
    const LaserRefinementView& view = (*views)[i];
    for (size_t k = 0; k < view.stripe_pixels.size(); ++k) {
      const double std_px =
          k < view.stripe_std_px.size() ? view.stripe_std_px[k] : median;
      relative[i].push_back(weighted ? std::clamp(std_px / median, 0.5, 3.0)
                                     : 1.0);
    }
  }
  auto scaled = [&](double sigma_px) {
    std::vector<std::vector<double>> out = relative;
    for (auto& view : out) {
      for (double& s : view) s *= sigma_px;
    }
    return out;
  };
  // First at nominal noise levels, then weighted by the noise the
  // residuals show, with the covariance.
  const Solved first = Solve(
      camera, parameterization, &poses, delta, *views, 0.2, scaled(0.2), false);
  const double corner_sigma = std::max(1e-3, first.corner_rms);
  const double stripe_scale = std::max(1e-3, 0.2 * first.stripe_normalised_rms);
  const Solved second = Solve(camera,
                              parameterization,
                              &poses,
                              delta,
                              *views,
                              corner_sigma,
                              scaled(stripe_scale),
                              true);

  LaserRefinementResult result;
  result.plane = parameterization.Apply(delta);
  if (result.plane.d < 0) {
    result.plane.normal = -result.plane.normal;
    result.plane.d = -result.plane.d;
  }
  result.corner_rms_px = second.corner_rms;
  result.stripe_rms_px = second.stripe_rms;
  result.converged = second.converged;
  if (second.covariance) {
    // Tilts about the nominal's axes equal those about the result's to
    // first order: the correction is small.
    result.std = second.covariance->diagonal().cwiseSqrt();
  }
  for (size_t i = 0; i < views->size(); ++i) {
    Eigen::Matrix3d r;
    ceres::AngleAxisToRotationMatrix(poses[i].data(),
                                     ceres::ColumnMajorAdapter3x3(r.data()));
    (*views)[i].cam_from_board =
        Rigid3d(r, Eigen::Vector3d(poses[i][3], poses[i][4], poses[i][5]));
  }
  return result;
}

}  // namespace stripeslam
