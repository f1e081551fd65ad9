#pragma once

#include "backend/scan_matching/likelihood_grid.h"
#include "backend/scan_matching/weighted_point.h"
#include "frontend/geometry/se2.h"

#include <Eigen/Core>

namespace stripeslam {

struct CeresScanMatcherOptions {
  // Pull towards the initial pose (per metre, per radian), relative to the
  // grid term whose weights sum to one: keeps a featureless corridor from
  // sliding. Small, so the grid decides where it can.
  double translation_weight = 0.05;
  double rotation_weight = 0.05;
  int max_iterations = 20;
  // The information of the match is (J^T J) / residual_sigma^2 of the
  // unnormalised grid residuals sqrt(w_i) (1 - G(T p_i)); neighbouring beams
  // are correlated, so the covariance is then floored by min_sigma_*.
  double residual_sigma = 0.5;
  double min_sigma_meters = 0.01;
  double min_sigma_radians = DegreesToRadians(0.25);
};

struct ScanRefinement {
  SE2d map_from_scan;
  double score = 0.0;  // weighted mean bicubic likelihood at the result
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // (x, y, theta)
  bool converged = false;
};

// Refines a pose by Ceres: maximises the bicubic-interpolated likelihood of
// the points in the grid, i.e. minimises
//   sum_i (w_i / W) (1 - G(R p_i + t))^2 + priors on (t - t0, theta - theta0).
ScanRefinement RefineScanMatch(const LikelihoodGrid& grid,
                               const WeightedPoints2D& points_in_scan,
                               const SE2d& initial_map_from_scan,
                               const CeresScanMatcherOptions& options);

}  // namespace stripeslam
