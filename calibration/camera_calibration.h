#pragma once

#include "calibration/board_target.h"
#include "calibration/stripe_pixels.h"
#include "frontend/geometry/pinhole_camera.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

struct CameraCalibrationOptions {
  BoardTarget board;
  bool fit_k3 = false;       // radtan k1 k2 p1 p2; k3 fixed at 0 unless set
  double reject_factor = 3;  // views above factor x median error go
  double reject_floor_px = 0.25;  // ... but never those below this
  int min_views = 3;
  // Photos with the laser on: corners under its stripe (this colour) are
  // left out (the laser's light pulls them).
  std::optional<LaserHue> laser_color;
};

// One image of the capture.
struct CalibrationView {
  std::string image;
  bool board_found = false;
  bool used = false;          // kept after outlier rejection
  double rms_px = 0;          // reprojection RMS of its corners
  double board_tilt_deg = 0;  // angle between board normal and optical axis
  std::vector<cv::Point2f> corners;
  // Per corner, whether it is used (empty: all): false under the stripe.
  std::vector<bool> corner_used;
  cv::Vec3d rvec, tvec;  // cam0_from_board, when used
};

struct CameraCalibration {
  PinholeCamera camera;
  // Standard deviations of fx, fy, cx, cy, k1, k2, p1, p2, k3.
  std::vector<double> std_intrinsics;
  std::vector<CalibrationView> views;
  double rms_px = 0;           // over the kept views
  int rejected_views = 0;      // dropped as outliers
  double tilt_spread_deg = 0;  // largest angle between two board normals
};

// Calibrates from views whose corners are already found (used by the
// folder version and by tests). Throws InputError(source, 0, ...) for too
// few views, views of different sizes, or degenerate poses.
CameraCalibration CalibrateFromViews(std::vector<CalibrationView> views,
                                     cv::Size image_size,
                                     const CameraCalibrationOptions& options,
                                     const std::string& source);

// Finds the board in every image and calibrates. Images where the board is
// not found are listed in the result (board_found = false), not fatal,
// unless fewer than min_views remain.
CameraCalibration CalibrateCameraFromImages(
    const std::vector<std::string>& images,
    const CameraCalibrationOptions& options,
    const std::string& source);

std::string FormatCameraReport(const CameraCalibration& calibration);

}  // namespace stripeslam
