#pragma once

#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

// The stripe-calibration/1 file (docs/formats.md): what `smooth` refined,
// what `calibrate` measured, or a simulated run's true values
// (RUN.truth.yaml beside the run folder).
struct CalibrationValues {
  std::optional<PinholeCamera> camera;  // intrinsics + distortion only

  std::string laser_frame = "cam0";
  std::optional<LaserPlaned> laser_plane;
  std::optional<Eigen::Vector3d>
      laser_plane_std;  // tilt a, tilt b [rad], d [m]

  // cam0_nominal_from_cam0_true, applied after the chain's cam0 link.
  std::optional<Eigen::Vector3d> camera_mount_xyz;
  std::optional<Eigen::Vector3d> camera_mount_rpy;
  std::optional<Eigen::Vector3d> camera_mount_std_xyz;
  std::optional<Eigen::Vector3d> camera_mount_std_rpy;

  // Reported (ground0 / run.yaml body) minus true: height [m], pitch, roll.
  std::optional<Eigen::Vector3d> ground_bias;
  std::optional<Eigen::Vector3d> ground_bias_std;
};

struct CalibrationFile {
  CalibrationValues values;
  std::optional<CalibrationValues> prior;  // what `smooth` started from
  std::vector<std::string> constrained_by_data;
};

// Reads a calibration file; throws InputError naming the file and line.
CalibrationFile ReadCalibrationFile(const std::string& path);
// Formats the YAML text (each section, then its `prior:` when present).
std::string FormatCalibrationFile(const CalibrationFile& file);

}  // namespace stripeslam
