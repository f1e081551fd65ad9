#include "calibration/motion_calibration.h"

#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace stripeslam {
namespace {

// Least squares A x = b with x >= 0, for a handful of unknowns: the best
// unconstrained solution over every subset of free unknowns that comes out
// non-negative (exact for the tiny problems here).
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& a,
                                        const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.cols());
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_cost = b.squaredNorm();
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> free;
    for (int j = 0; j < n; ++j) {
      if (mask & (1 << j)) free.push_back(j);
    }
    if (static_cast<int>(free.size()) > a.rows()) continue;
    Eigen::MatrixXd sub(a.rows(), free.size());
    for (size_t k = 0; k < free.size(); ++k) sub.col(k) = a.col(free[k]);
    const Eigen::VectorXd x_sub = sub.colPivHouseholderQr().solve(b);
    if ((x_sub.array() < 0).any() || !x_sub.allFinite()) continue;
    const double cost = (sub * x_sub - b).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (size_t k = 0; k < free.size(); ++k) best(free[k]) = x_sub(k);
    }
  }
  return best;
}

// Arc length of a constant-curvature walk from the origin, heading +x,
// that ends at a chord of length `chord` after turning `turn_rad`.
double ArcLength(double chord, double turn_rad) {
  const double half = std::abs(turn_rad) / 2;
  return half < 1e-9 ? chord : chord * half / std::sin(half);
}

double Rms(const std::vector<double>& errors) {
  if (errors.empty()) return 0;
  double sum = 0;
  for (double e : errors) sum += e * e;
  return std::sqrt(sum / errors.size());
}

}  // namespace

std::vector<MotionTrial> ReadMotionTrials(const std::string& csv_path) {
  const CsvFile csv = ReadCsvFile(csv_path);
  ExpectHeader(csv,
               {"trial_set",
                "distance_m",
                "mean_y_mm",
                "mean_x_mm",
                "mean_theta_rad",
                "std_y_mm",
                "std_x_mm",
                "std_theta_rad"});
  std::vector<MotionTrial> trials;
  for (const CsvRow& row : csv.rows) {
    MotionTrial t;
    t.line = row.line;
    t.trial_set = static_cast<int>(ParseInt64Field(csv, row, 0));
    t.distance_m = ParseDoubleField(csv, row, 1);
    t.mean_y_m = ParseDoubleField(csv, row, 2) * 1e-3;
    t.mean_x_m = ParseDoubleField(csv, row, 3) * 1e-3;
    t.mean_theta_rad = ParseDoubleField(csv, row, 4);
    t.std_y_m = ParseDoubleField(csv, row, 5) * 1e-3;
    t.std_x_m = ParseDoubleField(csv, row, 6) * 1e-3;
    t.std_theta_rad = ParseDoubleField(csv, row, 7);
    if (t.distance_m <= 0) {
      throw InputError(csv_path, row.line, "distance_m must be positive");
    }
    if (t.std_x_m < 0 || t.std_y_m < 0 || t.std_theta_rad < 0) {
      throw InputError(csv_path, row.line, "standard deviations must be >= 0");
    }
    trials.push_back(t);
  }
  if (trials.empty()) {
    throw InputError(csv_path, 0, "no trial rows: nothing to fit");
  }
  return trials;
}

MotionFit FitMotionModel(const std::vector<MotionTrial>& trials,
                         const MotionFitOptions& options,
                         const std::string& csv_path) {
  if (options.commanded_speed_m_s <= 0 || options.seconds_per_metre <= 0) {
    throw InputError(csv_path,
                     0,
                     "the commanded speed and the time per metre must be "
                     "positive");
  }
  MotionFit fit;
  // The heading change after each set's longest walk.
  std::map<int, const MotionTrial*> longest;
  for (const MotionTrial& t : trials) {
    auto& slot = longest[t.trial_set];
    if (slot == nullptr || t.distance_m > slot->distance_m) slot = &t;
  }
  fit.straight_sets = options.straight_sets;
  if (fit.straight_sets.empty()) {
    double previous = 0;
    bool first = true;
    for (const auto& [set, trial] : longest) {
      const double turn = std::abs(trial->mean_theta_rad) / trial->distance_m;
      if (first || turn < previous) fit.straight_sets.push_back(set);
      previous = turn;
      first = false;
    }
  }
  auto is_straight = [&](int set) {
    return std::find(fit.straight_sets.begin(), fit.straight_sets.end(), set) !=
           fit.straight_sets.end();
  };

  // Heading of the straight walks (thesis sign: right positive): a
  // heading offset taken in the first steps plus a drift per metre,
  //   theta = theta_start + k s,
  // then the lateral offset that heading leaves plus any sideways slip,
  //   |y| = (theta_start + slip) s + k s^2 / 2.
  // |y| because the transcription lost some minus signs.
  std::map<double, int> straight_distances;
  std::vector<const MotionTrial*> straight;
  for (const MotionTrial& t : trials) {
    if (!is_straight(t.trial_set)) continue;
    straight_distances[t.distance_m]++;
    straight.push_back(&t);
  }
  if (straight_distances.size() < 2) {
    throw InputError(csv_path,
                     0,
                     "the straight trial sets need at least two distances to "
                     "fit the drift (pass --straight-sets)");
  }
  const int m = static_cast<int>(straight.size());
  Eigen::MatrixXd a_heading(m, 2), a_lat(m, 1);
  Eigen::VectorXd b_heading(m), b_lat(m);
  for (int i = 0; i < m; ++i) {
    const MotionTrial& t = *straight[i];
    const double w = 1.0 / std::max(1e-3, t.std_theta_rad);
    a_heading.row(i) << w, w * t.distance_m;
    b_heading(i) = w * t.mean_theta_rad;
  }
  const Eigen::Vector2d heading_fit =
      a_heading.colPivHouseholderQr().solve(b_heading);
  const double start_right = heading_fit(0);
  const double drift_right = heading_fit(1);
  for (int i = 0; i < m; ++i) {
    const MotionTrial& t = *straight[i];
    const double s = t.distance_m;
    const double w = 1.0 / std::max(1e-3, t.std_y_m);
    a_lat(i, 0) = w * s;
    b_lat(i) =
        w * (std::abs(t.mean_y_m) - start_right * s - drift_right * s * s / 2);
  }
  const double lateral_right = a_lat.colPivHouseholderQr().solve(b_lat)(0);

  // Walked arc length against distance: L = ratio s - startup.
  Eigen::MatrixXd a_len(trials.size(), 2);
  Eigen::VectorXd b_len(trials.size());
  for (size_t i = 0; i < trials.size(); ++i) {
    const MotionTrial& t = trials[i];
    const double w = 1.0 / std::max(1e-3, t.std_x_m);
    const double chord = std::hypot(t.mean_x_m, t.mean_y_m);
    a_len(i, 0) = w * t.distance_m;
    a_len(i, 1) = -w;
    b_len(i) = w * ArcLength(chord, t.mean_theta_rad);
  }
  const Eigen::Vector2d length_fit = NonNegativeLeastSquares(a_len, b_len);
  fit.path_ratio = length_fit(0);
  fit.timing_speed_scale =
      1.0 / (options.commanded_speed_m_s * options.seconds_per_metre);

  // Noise: variances linear in the unknown squared sigmas.
  const int n = static_cast<int>(trials.size());
  std::vector<double> turn(n, 0.0);
  Eigen::MatrixXd a_x(n, 2), a_theta(n, 3), a_y(n, 2);
  Eigen::VectorXd b_x(n), b_theta(n), b_y(n);
  for (int i = 0; i < n; ++i) {
    const MotionTrial& t = trials[i];
    const double s = t.distance_m;
    if (!is_straight(t.trial_set)) {
      turn[i] = std::max(
          0.0, std::abs(t.mean_theta_rad) - start_right - drift_right * s);
    }
    // Relative errors: each trial's variance counts alike, so one wild set
    // (set 5 of the thesis) does not swamp the rest.
    const double wx = 1.0 / std::max(1e-6, t.std_x_m * t.std_x_m);
    const double wt = 1.0 / std::max(1e-6, t.std_theta_rad * t.std_theta_rad);
    a_x.row(i) << wx, wx * s;
    b_x(i) = wx * t.std_x_m * t.std_x_m;
    a_theta.row(i) << wt, wt * s, wt * turn[i] * turn[i];
    b_theta(i) = wt * t.std_theta_rad * t.std_theta_rad;
  }
  const Eigen::VectorXd var_x = NonNegativeLeastSquares(a_x, b_x);
  const Eigen::VectorXd var_theta = NonNegativeLeastSquares(a_theta, b_theta);
  for (int i = 0; i < n; ++i) {
    const MotionTrial& t = trials[i];
    const double s = t.distance_m;
    const double wy = 1.0 / std::max(1e-6, t.std_y_m * t.std_y_m);
    a_y.row(i) << wy, wy * s;
    b_y(i) = wy * (t.std_y_m * t.std_y_m - var_theta(1) * s * s * s / 3);
  }
  const Eigen::VectorXd var_y = NonNegativeLeastSquares(a_y, b_y);

  MotionModelParameters& p = fit.parameters;
  p.speed_scale = fit.timing_speed_scale * fit.path_ratio;
  p.drift_rad_per_m = -drift_right;  // REP-103: right is negative
  p.lateral_drift_m_per_m = -lateral_right;
  p.startup_heading_rad = -start_right;
  p.sigma_along_m_per_sqrt_m = std::sqrt(var_x(1));
  p.sigma_lateral_m_per_sqrt_m = std::sqrt(var_y(1));
  p.sigma_theta_rad_per_sqrt_m = std::sqrt(var_theta(1));
  p.sigma_theta_per_rad_turn = std::sqrt(var_theta(2));
  p.startup_distance_m = length_fit(1) / std::max(1e-9, fit.path_ratio);
  p.measurement_std_theta_rad = std::sqrt(var_theta(0));

  std::vector<double> e_theta, e_y, e_sx, e_sy, e_st;
  for (int i = 0; i < n; ++i) {
    const MotionTrial& t = trials[i];
    const double s = t.distance_m;
    MotionTrialFit row;
    row.trial = t;
    row.straight = is_straight(t.trial_set);
    row.path_length_m =
        ArcLength(std::hypot(t.mean_x_m, t.mean_y_m), t.mean_theta_rad);
    row.predicted_std_x_m = std::sqrt(var_x(0) + var_x(1) * s);
    row.predicted_std_y_m =
        std::sqrt(var_y(0) + var_y(1) * s + var_theta(1) * s * s * s / 3);
    row.predicted_std_theta_rad = std::sqrt(var_theta(0) + var_theta(1) * s +
                                            var_theta(2) * turn[i] * turn[i]);
    if (row.straight) {
      row.predicted_theta_rad = start_right + drift_right * s;
      row.predicted_y_m =
          (start_right + lateral_right) * s + drift_right * s * s / 2;
      e_theta.push_back(t.mean_theta_rad - row.predicted_theta_rad);
      e_y.push_back(std::abs(t.mean_y_m) - row.predicted_y_m);
    }
    e_sx.push_back(t.std_x_m - row.predicted_std_x_m);
    e_sy.push_back(t.std_y_m - row.predicted_std_y_m);
    e_st.push_back(t.std_theta_rad - row.predicted_std_theta_rad);
    fit.trials.push_back(row);
  }
  fit.rms_theta_rad = Rms(e_theta);
  fit.rms_y_m = Rms(e_y);
  fit.rms_std_x_m = Rms(e_sx);
  fit.rms_std_y_m = Rms(e_sy);
  fit.rms_std_theta_rad = Rms(e_st);
  return fit;
}

namespace {
std::string Num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}
}  // namespace

std::string FormatMotionYaml(const MotionFit& fit, const std::string& source) {
  const MotionModelParameters& p = fit.parameters;
  std::ostringstream out;
  out << "# Walk motion model, fitted by `stripeslam calibrate motion` from\n"
      << "# " << source << " (schema: docs/calibration.md).\n"
      << "format: stripe-motion/1\n"
      << "motion_model:\n"
      << "  speed_scale: " << Num(p.speed_scale)
      << "                 # true speed / commanded speed\n"
      << "  drift_rad_per_m: " << Num(p.drift_rad_per_m)
      << "             # heading change per metre walked (REP-103, "
         "negative = right)\n"
      << "  lateral_drift_m_per_m: " << Num(p.lateral_drift_m_per_m)
      << "       # sideways slip per metre (negative = right)\n"
      << "  sigma_along_m_per_sqrt_m: " << Num(p.sigma_along_m_per_sqrt_m)
      << "\n"
      << "  sigma_lateral_m_per_sqrt_m: " << Num(p.sigma_lateral_m_per_sqrt_m)
      << "\n"
      << "  sigma_theta_rad_per_sqrt_m: " << Num(p.sigma_theta_rad_per_sqrt_m)
      << "\n"
      << "  sigma_theta_per_rad_turn: " << Num(p.sigma_theta_per_rad_turn)
      << "\n"
      << "  startup_distance_m: " << Num(p.startup_distance_m)
      << "          # informational: distance lost as the gait starts\n"
      << "  startup_heading_rad: " << Num(p.startup_heading_rad)
      << "        # informational: heading taken in the first steps\n"
      << "fit:                               # informational\n"
      << "  straight_sets: [";
  for (size_t i = 0; i < fit.straight_sets.size(); ++i) {
    out << (i ? ", " : "") << fit.straight_sets[i];
  }
  out << "]\n"
      << "  timing_speed_scale: " << Num(fit.timing_speed_scale) << "\n"
      << "  path_ratio: " << Num(fit.path_ratio) << "\n"
      << "  measurement_std_theta_rad: " << Num(p.measurement_std_theta_rad)
      << "\n"
      << "  rms_theta_rad: " << Num(fit.rms_theta_rad) << "\n"
      << "  rms_y_m: " << Num(fit.rms_y_m) << "\n"
      << "  rms_std_x_m: " << Num(fit.rms_std_x_m) << "\n"
      << "  rms_std_y_m: " << Num(fit.rms_std_y_m) << "\n"
      << "  rms_std_theta_rad: " << Num(fit.rms_std_theta_rad) << "\n";
  return out.str();
}

std::string FormatMotionReport(const MotionFit& fit) {
  const MotionModelParameters& p = fit.parameters;
  std::ostringstream out;
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "speed scale %.4f (timing %.4f x walked/commanded path %.3f; "
                "start-up loss %.0f mm)\n",
                p.speed_scale,
                fit.timing_speed_scale,
                fit.path_ratio,
                p.startup_distance_m * 1e3);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "straight walks: start-up heading %.4f rad, then drift %.4f "
                "rad/m, slip %.1f mm/m (REP-103, negative = right)\n",
                p.startup_heading_rad,
                p.drift_rad_per_m,
                p.lateral_drift_m_per_m * 1e3);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "noise: along %.1f mm/sqrt(m), lateral %.1f mm/sqrt(m), "
                "heading %.4f rad/sqrt(m) + %.4f rad/rad turned "
                "(measurement floor %.4f rad)\n",
                p.sigma_along_m_per_sqrt_m * 1e3,
                p.sigma_lateral_m_per_sqrt_m * 1e3,
                p.sigma_theta_rad_per_sqrt_m,
                p.sigma_theta_per_rad_turn,
                p.measurement_std_theta_rad);
  out << line;
  out << "set  dist[m]  path[m]  theta obs/fit [rad]  |y| obs/fit [mm]  "
         "std x obs/fit [mm]  std y obs/fit [mm]  std theta obs/fit\n";
  for (const MotionTrialFit& row : fit.trials) {
    const MotionTrial& t = row.trial;
    char theta[32] = "      -      ", y[32] = "      -      ";
    if (row.straight) {
      std::snprintf(theta,
                    sizeof(theta),
                    "%.3f/%.3f",
                    t.mean_theta_rad,
                    row.predicted_theta_rad);
      std::snprintf(y,
                    sizeof(y),
                    "%.0f/%.0f",
                    std::abs(t.mean_y_m) * 1e3,
                    row.predicted_y_m * 1e3);
    }
    std::snprintf(line,
                  sizeof(line),
                  "%3d%s %7.4f  %7.3f  %19s  %16s  %8.1f/%-9.1f  %8.1f/%-9.1f"
                  "  %.3f/%.3f\n",
                  t.trial_set,
                  row.straight ? "*" : " ",
                  t.distance_m,
                  row.path_length_m,
                  theta,
                  y,
                  t.std_x_m * 1e3,
                  row.predicted_std_x_m * 1e3,
                  t.std_y_m * 1e3,
                  row.predicted_std_y_m * 1e3,
                  t.std_theta_rad,
                  row.predicted_std_theta_rad);
    out << line;
  }
  out << "(* = straight set)\n";
  std::snprintf(line,
                sizeof(line),
                "RMS residuals: theta %.3f rad, |y| %.1f mm, std x %.1f mm, "
                "std y %.1f mm, std theta %.3f rad\n",
                fit.rms_theta_rad,
                fit.rms_y_m * 1e3,
                fit.rms_std_x_m * 1e3,
                fit.rms_std_y_m * 1e3,
                fit.rms_std_theta_rad);
  out << line;
  return out.str();
}

}  // namespace stripeslam
