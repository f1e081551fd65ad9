#include "backend/scan_matching/ceres_scan_matcher.h"

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <cmath>
#include <memory>

namespace stripeslam {
namespace {

using GridAdapter = ceres::Grid2D<float, 1>;
using Interpolator = ceres::BiCubicInterpolator<GridAdapter>;

// Residual of point i at pose (x, y, theta):
//   r_i = s_i (1 - G(cell(R(theta) p_i + t))),  s_i = sqrt(w_i / W),
// G the bicubic interpolation of the likelihood grid (row = y, col = x).
class GridMatchResidual {
 public:
  GridMatchResidual(const Interpolator* interpolator,
                    const LikelihoodGrid* grid,
                    const WeightedPoints2D* points,
                    double weight_normaliser)
      : interpolator_(interpolator),
        grid_(grid),
        points_(points),
        weight_normaliser_(weight_normaliser) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]), s = sin(pose[2]);
    const T inv_resolution(1.0 / grid_->resolution());
    const T ox(grid_->origin().x()), oy(grid_->origin().y());
    for (size_t i = 0; i < points_->size(); ++i) {
      const Eigen::Vector2d& p = (*points_)[i].point;
      const T wx = pose[0] + c * p.x() - s * p.y();
      const T wy = pose[1] + s * p.x() + c * p.y();
      T value;
      interpolator_->Evaluate(
          (wy - oy) * inv_resolution, (wx - ox) * inv_resolution, &value);
      residual[i] = T(std::sqrt((*points_)[i].weight * weight_normaliser_)) *
                    (T(1.0) - value);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Interpolator* interpolator,
                                     const LikelihoodGrid* grid,
                                     const WeightedPoints2D* points,
                                     double weight_normaliser) {
    return new ceres::AutoDiffCostFunction<GridMatchResidual,
                                           ceres::DYNAMIC,
                                           3>(
        new GridMatchResidual(interpolator, grid, points, weight_normaliser),
        static_cast<int>(points->size()));
  }

 private:
  const Interpolator* interpolator_;
  const LikelihoodGrid* grid_;
  const WeightedPoints2D* points_;
  double weight_normaliser_;
};

// Prior towards the initial pose:
//   r = [w_t (x - x0), w_t (y - y0), w_r wrap(theta - theta0)].
class PosePriorResidual {
 public:
  PosePriorResidual(const SE2d& initial, double w_t, double w_r)
      : initial_(initial), w_t_(w_t), w_r_(w_r) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    residual[0] = T(w_t_) * (pose[0] - T(initial_.x));
    residual[1] = T(w_t_) * (pose[1] - T(initial_.y));
    residual[2] = T(w_r_) * NormalizeAngle(pose[2] - T(initial_.theta));
    return true;
  }

  static ceres::CostFunction* Create(const SE2d& initial,
                                     double w_t,
                                     double w_r) {
    return new ceres::AutoDiffCostFunction<PosePriorResidual, 3, 3>(
        new PosePriorResidual(initial, w_t, w_r));
  }

 private:
  SE2d initial_;
  double w_t_, w_r_;
};

}  // namespace

ScanRefinement RefineScanMatch(const LikelihoodGrid& grid,
                               const WeightedPoints2D& points_in_scan,
                               const SE2d& initial_map_from_scan,
                               const CeresScanMatcherOptions& options) {
  ScanRefinement result;
  result.map_from_scan = initial_map_from_scan;
  if (grid.empty() || points_in_scan.empty()) return result;
  double total_weight = 0.0;
  for (const WeightedPoint2D& p : points_in_scan) total_weight += p.weight;
  if (!(total_weight > 0)) return result;

  const GridAdapter adapter(
      grid.values().data(), 0, grid.height(), 0, grid.width());
  const Interpolator interpolator(adapter);

  double pose[3] = {initial_map_from_scan.x,
                    initial_map_from_scan.y,
                    initial_map_from_scan.theta};
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::CostFunction> grid_cost(GridMatchResidual::Create(
      &interpolator, &grid, &points_in_scan, 1.0 / total_weight));
  std::unique_ptr<ceres::CostFunction> prior_cost(
      PosePriorResidual::Create(initial_map_from_scan,
                                options.translation_weight,
                                options.rotation_weight));
  problem.AddResidualBlock(grid_cost.get(), nullptr, pose);
  problem.AddResidualBlock(prior_cost.get(), nullptr, pose);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.map_from_scan = SE2d(pose[0], pose[1], NormalizeAngle(pose[2]));

  // Score and Jacobian of the unnormalised grid term at the result.
  const int n = static_cast<int>(points_in_scan.size());
  std::unique_ptr<ceres::CostFunction> raw_cost(
      GridMatchResidual::Create(&interpolator, &grid, &points_in_scan, 1.0));
  std::vector<double> residuals(static_cast<size_t>(n));
  std::vector<double> jacobian(static_cast<size_t>(3 * n));
  double* jacobians[1] = {jacobian.data()};
  const double* parameters[1] = {pose};
  if (!raw_cost->Evaluate(parameters, residuals.data(), jacobians)) {
    return result;
  }
  double score_sum = 0.0;
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double w = points_in_scan[static_cast<size_t>(i)].weight;
    if (w > 0) score_sum += w * (1.0 - residuals[i] / std::sqrt(w));
    const Eigen::Map<const Eigen::RowVector3d> row(&jacobian[3 * i]);
    jtj += row.transpose() * row;
  }
  result.score = score_sum / total_weight;
  const double inv_sigma2 =
      1.0 / (options.residual_sigma * options.residual_sigma);
  Eigen::Matrix3d information = jtj * inv_sigma2;
  information.diagonal().array() += 1e-6;
  Eigen::Matrix3d covariance = information.inverse();
  covariance(0, 0) += options.min_sigma_meters * options.min_sigma_meters;
  covariance(1, 1) += options.min_sigma_meters * options.min_sigma_meters;
  covariance(2, 2) += options.min_sigma_radians * options.min_sigma_radians;
  result.information = covariance.inverse();
  result.information =
      0.5 * (result.information + result.information.transpose());
  return result;
}

}  // namespace stripeslam
