#pragma once

#include "calibration/board_target.h"
#include "calibration/stripe_pixels.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

struct LaserCalibrationOptions {
  BoardTarget board;
  LaserHue color;
  int min_views = 3;
  int min_stripe_pixels = 10;  // per view, else "no stripe"
  double ransac_threshold_m = 0.001;
  double min_spread_m = 0.003;  // across the stripe lines
  // Stripe pixels weighted by their profile fit's centre std in the joint
  // refinement (else all alike).
  bool weight_stripe_pixels = true;
  // Corners this close to the stripe (in corner-refinement windows plus
  // the stripe's width) are left out of the joint refinement: the laser's
  // light across a corner pulls its subpixel position.
  bool drop_corners_under_stripe = true;
};

struct LaserView {
  std::string image;
  bool board_found = false;
  bool used = false;
  std::vector<cv::Point2f> corners;
  std::vector<Eigen::Vector2d> stripe_pixels;
  // Per stripe pixel, its centre's std along the search axis (empty: the
  // same for all), and that axis ((0, 1) columns, (1, 0) rows).
  std::vector<double> stripe_std_px;
  Eigen::Vector2d stripe_search_axis = Eigen::Vector2d(0, 1);
  double stripe_width_px = 1;  // median Gaussian sigma across the stripe
  Rigid3d cam_from_board;
  int inliers = 0;
};

struct LaserCalibration {
  LaserPlaned plane;                   // in cam0, refined
  LaserPlaned ransac_plane;            // before the joint refinement
  std::optional<Eigen::Vector3d> std;  // tilt a, tilt b [rad], d [m]
  double plane_rms_mm = 0;   // stripe points (refined boards) to plane
  double stripe_rms_px = 0;  // stripe pixels to the projected line
  double corner_rms_px = 0;
  int points = 0, inliers = 0;
  std::vector<LaserView> views;
};

// From views whose corners and stripe pixels are found: poses by solvePnP,
// stripe pixels onto their boards, RANSAC plane, joint refinement. Throws
// InputError(source, 0, ...) for too few views with a board and a stripe,
// and for degenerate poses (stripe lines that do not span a plane).
LaserCalibration CalibrateLaserFromViews(std::vector<LaserView> views,
                                         const PinholeCamera& camera,
                                         const LaserCalibrationOptions& options,
                                         const std::string& source);

// Finds the board and the stripe (masked to the board) in every image.
LaserCalibration CalibrateLaserFromImages(
    const std::vector<std::string>& images,
    const PinholeCamera& camera,
    const LaserCalibrationOptions& options,
    const std::string& source);

// The stripe pixels of one image on the found board (exposed for tests
// and overlays).
std::vector<StripePixel> StripePixelsOnBoard(
    const cv::Mat& image,
    const PinholeCamera& camera,
    const BoardTarget& board,
    const std::vector<cv::Point2f>& corners,
    const LaserHue& color);

std::string FormatLaserReport(const LaserCalibration& calibration);

}  // namespace stripeslam
