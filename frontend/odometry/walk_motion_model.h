#pragma once

#include "frontend/io/time_series.h"
#include "frontend/odometry/motion_model.h"

#include <string>

namespace stripeslam {

// The walk-command motion model (motion.yaml `motion_model:`, format
// stripe-motion/1, written by `stripeslam calibrate motion`; REP-103
// signs, so theta and y are positive to the left). Per metre walked the
// heading turns by drift_rad_per_m and the body slips sideways by
// lateral_drift_m_per_m; the true speed is speed_scale x the command.
// Noise per metre walked d and per radian turned:
//   var_along = s_along^2 d,  var_lateral = s_lateral^2 d,
//   var_theta = s_theta^2 d                (random walks, per step)
//   sigma_theta += s_turn |commanded turn|  (a turn-rate scale error,
//                                            correlated over the interval)
// Lateral error from heading noise grows as d^3 through the composition.
// Defaults from the thesis's walk trials (Crews 2006, Appendix B): a 1 m
// walk took 7.82 s at 100 mm/s (scale 1.28), straight walks drifted right
// by ~0.13 rad/m, and the end poses scattered by ~25 mm along and
// ~0.06 rad in heading after 1 m.
struct WalkMotionParameters {
  double speed_scale = 1.28;
  double drift_rad_per_m = -0.13;
  double lateral_drift_m_per_m = 0.0;
  double sigma_along_m_per_sqrt_m = 0.025;
  double sigma_lateral_m_per_sqrt_m = 0.01;
  double sigma_theta_rad_per_sqrt_m = 0.06;
  double sigma_theta_per_rad_turn = 0.05;
};

// Reads the `motion_model:` mapping of a motion.yaml; missing keys keep
// their defaults. Throws InputError (file, line) for a wrong value.
WalkMotionParameters ReadWalkMotionParameters(const std::string& path);

// Integrates cmd0 (v [m/s], omega [rad/s], each held until the next row;
// zero before the first row) in steps of at most 0.1 s.
class WalkCommandMotionModel : public MotionModel {
 public:
  WalkCommandMotionModel(TimeSeries commands,
                         WalkMotionParameters parameters = {});

  std::string Name() const override { return "walk_command"; }
  const WalkMotionParameters& parameters() const { return parameters_; }
  RelativeMotion MotionBetween(int64_t t0_ns, int64_t t1_ns) const override;

 private:
  TimeSeries commands_;
  WalkMotionParameters parameters_;
};

}  // namespace stripeslam
