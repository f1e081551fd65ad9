#include "simulation/true_calibration.h"

namespace stripeslam {

TrueCalibration PerturbCalibration(const PinholeCamera& camera,
                                   const LaserPlaned& nominal_plane,
                                   const CalibrationPerturbation& p,
                                   Rng* rng) {
  TrueCalibration truth;
  truth.camera = camera;
  // Tilt the plane about its two in-plane axes by 1-3 degrees each, with
  // random signs, and shift its offset by 1-3 mm.
  const LaserPlaneParameterization parameterization(nominal_plane);
  const double tilt_a = rng->Sign() * rng->Uniform(p.min_plane_tilt_radians,
                                                   p.max_plane_tilt_radians);
  const double tilt_b = rng->Sign() * rng->Uniform(p.min_plane_tilt_radians,
                                                   p.max_plane_tilt_radians);
  const double offset = rng->Sign() * rng->Uniform(p.min_plane_offset_meters,
                                                   p.max_plane_offset_meters);
  const double delta[3] = {std::tan(tilt_a), std::tan(tilt_b), offset};
  truth.laser_plane = parameterization.Apply<double>(delta);
  truth.camera_mount_xyz =
      Eigen::Vector3d(rng->Gaussian(p.mount_translation_std_meters),
                      rng->Gaussian(p.mount_translation_std_meters),
                      rng->Gaussian(p.mount_translation_std_meters));
  truth.camera_mount_rpy =
      Eigen::Vector3d(rng->Gaussian(p.mount_rotation_std_radians),
                      rng->Gaussian(p.mount_rotation_std_radians),
                      rng->Gaussian(p.mount_rotation_std_radians));
  truth.ground_bias = Eigen::Vector3d(
      rng->Gaussian(p.ground_height_bias_std_meters),
      rng->Sign() * rng->Uniform(p.min_ground_pitch_bias_radians,
                                 p.max_ground_pitch_bias_radians),
      rng->Gaussian(p.ground_roll_bias_std_radians));
  return truth;
}

CalibrationFile ToCalibrationFile(const TrueCalibration& truth) {
  CalibrationFile file;
  CalibrationValues& v = file.values;
  v.camera = truth.camera;
  v.laser_frame = truth.laser_frame;
  v.laser_plane = truth.laser_plane;
  v.camera_mount_xyz = truth.camera_mount_xyz;
  v.camera_mount_rpy = truth.camera_mount_rpy;
  v.ground_bias = truth.ground_bias;
  return file;
}

}  // namespace stripeslam
