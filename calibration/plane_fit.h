#pragma once

#include "frontend/geometry/laser_plane.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace stripeslam {

// A plane fitted to 3D points, with the points that support it.
struct PlaneFit {
  LaserPlaned plane;         // n . X + d = 0, |n| = 1, d >= 0
  std::vector<int> inliers;  // indices into the input points
  double rms_meters = 0;     // point-to-plane RMS over the inliers
  // Singular values of the centred inlier cloud (descending): the second
  // says whether the points span a plane or only a line.
  Eigen::Vector3d spread_meters = Eigen::Vector3d::Zero();
};

// Total least squares plane through the given points (all of them), signed
// so that d >= 0. Needs >= 3 points.
PlaneFit FitPlaneLeastSquares(const std::vector<Eigen::Vector3d>& points);

struct RansacOptions {
  double inlier_threshold_meters = 0.002;
  int iterations = 500;
  uint32_t seed = 1;  // fixed: the same points give the same plane
};

// RANSAC on minimal 3-point samples, then a least-squares refit on the
// inliers of the best sample (and once more on the refit's inliers).
PlaneFit FitPlaneRansac(const std::vector<Eigen::Vector3d>& points,
                        const RansacOptions& options = {});

}  // namespace stripeslam
