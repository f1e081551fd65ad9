#include "calibration/motion_calibration.h"

#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace stripeslam {
namespace {

// Trials made from known parameters (thesis sign: right positive).
std::vector<MotionTrial> MakeTrials(double start, double drift, double slip) {
  std::vector<MotionTrial> trials;
  const double distances[] = {1.0, 0.5, 0.25, 0.125};
  const double turn_per_m[] = {0.0, 0.4, 0.8, 1.2};
  for (int set = 1; set <= 4; ++set) {
    for (double s : distances) {
      MotionTrial t;
      t.trial_set = set;
      t.distance_m = s;
      const double turn = turn_per_m[set - 1] * s;
      t.mean_theta_rad = start + drift * s + turn;
      const double path = 1.25 * s - 0.02;  // path ratio 1.25
      const double heading = t.mean_theta_rad;
      // The chord of a constant-curvature arc.
      const double chord =
          heading == 0 ? path : path * std::sin(heading / 2) / (heading / 2);
      t.mean_x_m = chord * std::cos(heading / 2);
      t.mean_y_m = chord * std::sin(heading / 2);
      if (set == 1) t.mean_y_m = (start + slip) * s + drift * s * s / 2;
      t.std_x_m = std::sqrt(0.02 * 0.02 * s);
      t.std_y_m = std::sqrt(0.03 * 0.03 * s + 0.05 * 0.05 * s * s * s / 3);
      t.std_theta_rad = std::sqrt(0.05 * 0.05 * s + 0.1 * 0.1 * turn * turn);
      trials.push_back(t);
    }
  }
  return trials;
}

TEST(MotionCalibration, RecoversKnownParameters) {
  const auto trials = MakeTrials(0.05, 0.1, 0.01);
  MotionFitOptions options;
  options.straight_sets = {1};
  const MotionFit fit = FitMotionModel(trials, options, "test.csv");
  const MotionModelParameters& p = fit.parameters;
  EXPECT_NEAR(p.startup_heading_rad, -0.05, 1e-6);
  EXPECT_NEAR(p.drift_rad_per_m, -0.1, 1e-6);
  EXPECT_NEAR(p.lateral_drift_m_per_m, -0.01, 1e-6);
  EXPECT_NEAR(fit.path_ratio, 1.25, 0.01);
  EXPECT_NEAR(p.speed_scale, 1.25 / (0.1 * 7.82), 0.02);
  EXPECT_NEAR(p.sigma_along_m_per_sqrt_m, 0.02, 1e-4);
  EXPECT_NEAR(p.sigma_lateral_m_per_sqrt_m, 0.03, 1e-3);
  EXPECT_NEAR(p.sigma_theta_rad_per_sqrt_m, 0.05, 2e-3);
  EXPECT_NEAR(p.sigma_theta_per_rad_turn, 0.1, 5e-3);
}

TEST(MotionCalibration, FindsStraightSetsAtTheStartOfEachSeries) {
  auto trials = MakeTrials(0.0, 0.1, 0.0);
  auto second = MakeTrials(0.0, 0.1, 0.0);
  for (auto& t : second) {
    t.trial_set += 4;
    trials.push_back(t);
  }
  const MotionFit fit = FitMotionModel(trials, {}, "test.csv");
  EXPECT_EQ(fit.straight_sets, (std::vector<int>{1, 5}));
}

TEST(MotionCalibration, ThesisTrialsGiveThePublishedSpeedScale) {
  const std::string path = "../shared/data/thesis/motion_trials_summary.csv";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "../shared/data not present";
  }
  const MotionFit fit = FitMotionModel(ReadMotionTrials(path), {}, path);
  EXPECT_EQ(fit.straight_sets, (std::vector<int>{1, 6}));
  // 7.82 s per metre at 100 mm/s, the walked path close to the programmed.
  EXPECT_NEAR(fit.parameters.speed_scale, 1.28, 0.05);
  // The straight walks end to the right (REP-103 negative).
  EXPECT_LT(fit.parameters.startup_heading_rad + fit.parameters.drift_rad_per_m,
            0);
  EXPECT_GT(fit.parameters.sigma_along_m_per_sqrt_m, 0.01);
  EXPECT_LT(fit.parameters.sigma_along_m_per_sqrt_m, 0.04);
  const std::string yaml = FormatMotionYaml(fit, path);
  EXPECT_NE(yaml.find("motion_model:"), std::string::npos);
  EXPECT_NE(yaml.find("sigma_theta_per_rad_turn:"), std::string::npos);
}

TEST(MotionCalibration, RejectsTrialsWithoutTwoStraightDistances) {
  auto trials = MakeTrials(0.0, 0.1, 0.0);
  MotionFitOptions options;
  options.straight_sets = {9};
  EXPECT_THROW(FitMotionModel(trials, options, "x.csv"), InputError);
}

TEST(MotionCalibration, ReadRejectsABadHeader) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "stripeslam_bad_trials.csv")
          .string();
  std::ofstream(path) << "#set,distance\n1,1.0\n";
  EXPECT_THROW(ReadMotionTrials(path), InputError);
}

}  // namespace
}  // namespace stripeslam
