#pragma once

#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace stripeslam {

// One board view as the joint refinement sees it.
struct LaserRefinementView {
  Rigid3d cam_from_board;  // initial (solvePnP), refined
  std::vector<Eigen::Vector3d> corners_in_board;
  std::vector<Eigen::Vector2d> corner_pixels;
  std::vector<Eigen::Vector2d> stripe_pixels;  // inliers only
  // Each stripe centre's std along the axis it was measured on (a column
  // (0, 1) or a row (1, 0)): its relative weight in the refinement.
  std::vector<double> stripe_std_px;
  Eigen::Vector2d search_axis = Eigen::Vector2d(0, 1);
};

struct LaserRefinementResult {
  LaserPlaned plane;
  // Standard deviation of the plane (tilt a, tilt b [rad] about the
  // LaserPlaneParameterization axes of the result, d [m]); empty when the
  // covariance is rank deficient (degenerate poses).
  std::optional<Eigen::Vector3d> std;
  double corner_rms_px = 0;
  double stripe_rms_px = 0;
  bool converged = false;
};

// Jointly refines the board poses and the laser plane (in cam0) with
// pixel residuals: each corner's reprojection error, and each stripe
// pixel's distance in the image from the projected line where the plane
// meets its board. Pixel noise levels come from the residuals themselves
// (a first solve at unit weights), then the plane's covariance from
// ceres::Covariance. `weighted`: stripe pixels weighted by their centre's
// std (stripe_std_px), else all alike. The views' poses are updated in
// place.
LaserRefinementResult RefineLaserPlane(const PinholeCamera& camera,
                                       const LaserPlaned& initial_plane,
                                       std::vector<LaserRefinementView>* views,
                                       bool weighted = true);

}  // namespace stripeslam
