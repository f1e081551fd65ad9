#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/se2.h"
#include "frontend/io/recorded_run.h"
#include "simulation/random.h"
#include "simulation/scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace stripeslam {

// The ERS-7-like robot of the recorded-run spec: body 0.18 m over the floor,
// head_tilt, head_pan, head_nod and the fixed cam0 link.
RunConfig Ers7RunConfig(const std::string& run_name);
// The ERS-7 camera at 208 x 160 (Tekkotsu calibration, thesis Appendix A).
PinholeCamera Ers7Camera();
// The nominal laser plane in cam0: 3.5 cm below the optical centre, tilted
// 4 degrees down from the optical axis.
LaserPlaned NominalLaserPlane();

// Head motion: pan sweeps side to side, tilt looks down so the stripe
// falls on walls 0.25-0.9 m away and on the floor beyond.
struct HeadMotionOptions {
  double pan_amplitude_radians = DegreesToRadians(50);
  double pan_period_seconds = 6.0;
  double tilt_center_radians = 0.30;  // positive = looking down
  double tilt_amplitude_radians = 0.07;
  double tilt_period_seconds = 13.0;
  double nod_radians = 0.0;
};

// Joint values in chain order (head_tilt, head_pan, head_nod) at a time.
std::vector<double> HeadJointsAt(const HeadMotionOptions& options,
                                 double time_seconds);

// Trot-induced body motion over `base` while walking.
struct GaitOptions {
  double body_height_meters = 0.18;
  double frequency_hz = 2.0;
  double pitch_amplitude_radians = DegreesToRadians(1.5);
  double roll_amplitude_radians = DegreesToRadians(1.2);
  double bob_amplitude_meters = 0.003;
};

// True body attitude; `walking` in [0, 1] scales the oscillation.
BodyAttitude<double> BodyAttitudeAt(const GaitOptions& options,
                                    double time_seconds,
                                    double walking);

// How the legged robot's true motion departs from its walk command
// (thesis Appendix B, section 3.6): faster than commanded, drifting right,
// with scatter that grows with the distance walked.
struct MotionTruthOptions {
  double commanded_speed = 0.1;         // m/s
  double speed_scale = 1.28;            // true / commanded (7.8 s per metre)
  double speed_scale_std = 0.03;        // varies from run to run (relative)
  double yaw_drift_per_meter = -0.127;  // rad per metre walked (right)
  double yaw_drift_std = 0.02;
  double lateral_drift_per_meter = -0.0635;  // m per metre walked (right)
  double lateral_drift_std = 0.01;
  double turn_gain = 1.0;  // true / commanded yaw rate
  double turn_gain_std = 0.05;
  // Random-walk scatter per square-root metre walked.
  double heading_noise_per_sqrt_meter = 0.06;
  double along_noise_per_sqrt_meter = 0.025;
  double lateral_noise_per_sqrt_meter = 0.01;
  double noise_interval_seconds = 0.25;  // one gait cycle of random push
  double command_rate_hz = 10;
  double max_command_omega = 0.8;  // rad/s
  double lookahead_meters = 0.25;  // pure pursuit
};

// The per-run values drawn from MotionTruthOptions.
struct MotionTruth {
  double speed_scale = 1.28;
  double yaw_drift_per_meter = -0.127;
  double lateral_drift_per_meter = -0.0635;
  double turn_gain = 1.0;
};
MotionTruth DrawMotionTruth(const MotionTruthOptions& options, Rng* rng);

// The integrated true base trajectory and the commands that drove it.
struct TrueMotion {
  int64_t start_ns = 0;
  int64_t step_ns = 1000000;           // 1 ms integration step
  std::vector<Eigen::Vector3d> poses;  // x, y, theta (unwrapped) per step
  std::vector<int64_t> command_ns;
  std::vector<Eigen::Vector2d> commands;  // v, omega
  int64_t route_done_ns = -1;  // when an open route ended (robot stops)

  int64_t end_ns() const {
    return start_ns + step_ns * static_cast<int64_t>(poses.size() - 1);
  }
  // Pose at a time, interpolated (theta unwrapped); held beyond the ends.
  Eigen::Vector3d PoseAt(int64_t t_ns) const;
  SE2d WorldFromBase(int64_t t_ns) const;
  // 1 while walking, easing to 0 over half a second after the stop.
  double WalkingAt(int64_t t_ns) const;
};

// Drives the scene's route with a pure-pursuit follower that steers on the
// true pose. Runs for `duration_ns` when positive, otherwise until the
// route (and its laps) is done.
TrueMotion SimulateMotion(const Scene& scene,
                          const MotionTruthOptions& options,
                          const MotionTruth& truth,
                          uint64_t seed,
                          int64_t start_ns,
                          int64_t duration_ns);

}  // namespace stripeslam
