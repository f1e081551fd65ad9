#pragma once

#include <string>
#include <vector>

namespace stripeslam {

// One row of the thesis's walk trials (Appendix B, AVERAGE / STDEV rows):
// the mean and spread of the end pose after walking `distance_m` at the
// commanded speed, in the thesis's trial frame (x forward, y and theta
// positive to the robot's right, as the straight walks, which the thesis
// says drift right, all have theta > 0). Millimetres converted to metres.
struct MotionTrial {
  int trial_set = 0;
  double distance_m = 0;
  double mean_y_m = 0, mean_x_m = 0, mean_theta_rad = 0;
  double std_y_m = 0, std_x_m = 0, std_theta_rad = 0;
  int line = 0;  // in the CSV, for messages
};

// Reads motion_trials_summary.csv; throws InputError on a bad file.
std::vector<MotionTrial> ReadMotionTrials(const std::string& csv_path);

// The walk-command motion model of motion.yaml, REP-103 signs (theta and y
// positive to the left): per metre walked, the heading turns by
// drift_rad_per_m and the body slips sideways by lateral_drift_m_per_m on
// top of the commanded motion; the true speed is speed_scale x command.
// The heading the gait takes in its first steps (startup_heading_rad) is
// informational: the trials show it, a long run pays it once.
// Noise is a random walk in distance, plus heading noise per radian turned:
//   var_along = s_along^2 d,  var_lateral = s_lat^2 d + s_theta^2 d^3 / 3,
//   var_theta = s_theta^2 d + (s_turn |turn|)^2.
struct MotionModelParameters {
  double speed_scale = 1.28;
  double drift_rad_per_m = 0;
  double lateral_drift_m_per_m = 0;
  double sigma_along_m_per_sqrt_m = 0;
  double sigma_lateral_m_per_sqrt_m = 0;
  double sigma_theta_rad_per_sqrt_m = 0;
  double sigma_theta_per_rad_turn = 0;
  // Informational (not needed to integrate commands): distance lost while
  // the gait starts, and the end-point measurement floors.
  double startup_distance_m = 0;
  double startup_heading_rad = 0;
  double measurement_std_theta_rad = 0;
};

struct MotionFitOptions {
  double commanded_speed_m_s = 0.1;
  double seconds_per_metre = 7.82;  // thesis timing at 100 mm/s
  // Trial sets walked straight; empty = automatic: the first set of each
  // series (turn rates grow within a series, so a series starts where the
  // heading change after the longest walk drops).
  std::vector<int> straight_sets;
};

// How well the model explains one trial (for the printed report).
struct MotionTrialFit {
  MotionTrial trial;
  bool straight = false;
  double path_length_m = 0;  // arc length through the mean end point
  double predicted_std_x_m = 0, predicted_std_y_m = 0,
         predicted_std_theta_rad = 0;
  double predicted_theta_rad = 0;  // straight sets only (thesis sign)
  double predicted_y_m = 0;        // straight sets only, magnitude
};

struct MotionFit {
  MotionModelParameters parameters;
  std::vector<int> straight_sets;
  double timing_speed_scale = 0;  // 1 / (v_cmd * s_per_m)
  double path_ratio = 0;          // walked arc length per commanded metre
  std::vector<MotionTrialFit> trials;
  double rms_theta_rad = 0;  // straight sets: mean heading residual
  double rms_y_m = 0;        // straight sets: |mean y| residual
  double rms_std_x_m = 0;    // all sets: spread residuals
  double rms_std_y_m = 0;
  double rms_std_theta_rad = 0;
};

// Fits the model; throws InputError(csv_path, 0, ...) when the trials do
// not constrain it (no straight set, fewer than two distances).
MotionFit FitMotionModel(const std::vector<MotionTrial>& trials,
                         const MotionFitOptions& options,
                         const std::string& csv_path);

// motion.yaml text (schema in docs/calibration.md).
std::string FormatMotionYaml(const MotionFit& fit, const std::string& source);
// A human summary: parameters and per-set residuals.
std::string FormatMotionReport(const MotionFit& fit);

}  // namespace stripeslam
