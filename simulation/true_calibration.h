#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"
#include "frontend/io/calibration_file.h"
#include "simulation/random.h"

#include <Eigen/Core>

#include <string>

namespace stripeslam {

// The values a simulated run was rendered with, which the run's YAMLs give
// only nominally: the back end's job is to recover them.
struct TrueCalibration {
  PinholeCamera camera;
  LaserPlaned laser_plane;  // in laser_frame: the true cam0, or body
  std::string laser_frame = "cam0";
  // cam0_nominal_from_cam0_true, applied after the chain's cam0 link.
  Eigen::Vector3d camera_mount_xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d camera_mount_rpy = Eigen::Vector3d::Zero();
  // Reported (ground0) minus true: height [m], pitch, roll [rad].
  Eigen::Vector3d ground_bias = Eigen::Vector3d::Zero();

  Rigid3d Cam0NominalFromCam0True() const {
    return RigidFromXyzRpy<double>(camera_mount_xyz, camera_mount_rpy);
  }
};

// How far the truth departs from the nominal values.
struct CalibrationPerturbation {
  double min_plane_tilt_radians = DegreesToRadians(1.0);
  double max_plane_tilt_radians = DegreesToRadians(3.0);
  double min_plane_offset_meters = 0.001;
  double max_plane_offset_meters = 0.003;
  double mount_translation_std_meters = 0.0015;
  double mount_rotation_std_radians = 0.003;
  double min_ground_pitch_bias_radians = DegreesToRadians(0.5);
  double max_ground_pitch_bias_radians = DegreesToRadians(1.0);
  double ground_height_bias_std_meters = 0.003;
  double ground_roll_bias_std_radians = DegreesToRadians(0.3);
};

// Draws the truth around the nominal camera and plane (seeded).
TrueCalibration PerturbCalibration(const PinholeCamera& camera,
                                   const LaserPlaned& nominal_plane,
                                   const CalibrationPerturbation& perturbation,
                                   Rng* rng);

// The stripe-calibration/1 content of RUN.truth.yaml.
CalibrationFile ToCalibrationFile(const TrueCalibration& truth);

}  // namespace stripeslam
