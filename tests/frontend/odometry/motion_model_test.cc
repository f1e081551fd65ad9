#include "frontend/odometry/motion_model.h"

#include "frontend/io/input_error.h"
#include "frontend/odometry/odometry_motion_model.h"
#include "frontend/odometry/walk_motion_model.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace stripeslam {
namespace {

constexpr int64_t kSecond = 1000000000;

TimeSeries Commands(const std::vector<std::array<double, 3>>& rows) {
  TimeSeries s;
  s.columns = {"v", "omega"};
  s.values.resize(rows.size(), 2);
  for (size_t i = 0; i < rows.size(); ++i) {
    s.timestamps_ns.push_back(static_cast<int64_t>(rows[i][0] * kSecond));
    s.values.row(i) << rows[i][1], rows[i][2];
  }
  return s;
}

void ExpectPoseNear(const SE2d& a, const SE2d& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(NormalizeAngle(a.theta - b.theta), 0, tolerance);
}

TEST(WalkCommandMotionModel, StraightWalkScalesDriftsAndSpreads) {
  const WalkCommandMotionModel model(
      Commands({{0, 0.1, 0}, {10, 0, 0}, {12, 0, 0}}));
  const RelativeMotion m = model.MotionBetween(0, 12 * kSecond);
  const double walked = 1.28;  // 0.1 m/s x 10 s x 1.28
  const SE2d expected = SE2d::Exp(Eigen::Vector3d(walked, 0, -0.13 * walked));
  ExpectPoseNear(m.mean, expected, 1e-9);
  EXPECT_LT(m.mean.y, 0);  // drifts to the right
  // Heading: a random walk in distance.
  EXPECT_NEAR(m.covariance(2, 2), 0.06 * 0.06 * walked, 1e-6);
  // Along-track: close to x for a small heading change.
  EXPECT_NEAR(std::sqrt(m.covariance(0, 0)), 0.025 * std::sqrt(walked), 3e-3);
  // Lateral grows faster than the lateral random walk alone (heading noise).
  EXPECT_GT(m.covariance(1, 1), 0.01 * 0.01 * walked * 2);
  EXPECT_GT(m.covariance.determinant(), 0);
}

TEST(WalkCommandMotionModel, ComposesAndInvertsConsistently) {
  const WalkCommandMotionModel model(Commands(
      {{0, 0.08, 0.2}, {3.3, 0.1, -0.3}, {6.1, 0.0, 0.5}, {8, 0.1, 0}}));
  const int64_t t0 = 1 * kSecond, t1 = 4700000000, t2 = 9 * kSecond;
  const RelativeMotion a = model.MotionBetween(t0, t1);
  const RelativeMotion b = model.MotionBetween(t1, t2);
  const RelativeMotion ab = model.MotionBetween(t0, t2);
  ExpectPoseNear(Compose(a, b).mean, ab.mean, 1e-9);
  const RelativeMotion back = model.MotionBetween(t2, t0);
  ExpectPoseNear(back.mean, ab.mean.inverse(), 1e-9);
  EXPECT_GT(back.covariance.determinant(), 0);
  // More time, more uncertainty.
  EXPECT_GT(ab.covariance.trace(), a.covariance.trace());
}

TEST(WalkCommandMotionModel, TurnInPlaceHasTurnScaleNoise) {
  WalkMotionParameters p;
  p.sigma_theta_per_rad_turn = 0.1;
  const WalkCommandMotionModel model(Commands({{0, 0, 0.5}, {4, 0, 0}}), p);
  const RelativeMotion m = model.MotionBetween(0, 4 * kSecond);
  EXPECT_NEAR(m.mean.theta, 2.0, 1e-9);
  EXPECT_NEAR(m.mean.x, 0, 1e-12);
  EXPECT_NEAR(std::sqrt(m.covariance(2, 2)), 0.1 * 2.0, 1e-6);
}

TEST(WalkCommandMotionModel, CovarianceMatchesSampledWalks) {
  // Monte Carlo: walk the same commands with each step's noise drawn from
  // the model's own per-step variances; the spread matches the propagation.
  WalkMotionParameters p;
  p.sigma_theta_per_rad_turn = 0;
  const TimeSeries commands = Commands({{0, 0.1, 0.1}, {8, 0.1, 0}});
  const WalkCommandMotionModel model(commands, p);
  const RelativeMotion m = model.MotionBetween(0, 8 * kSecond);
  std::mt19937 random(7);
  std::normal_distribution<double> unit;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  const int trials = 4000;
  for (int trial = 0; trial < trials; ++trial) {
    SE2d pose;
    for (int step = 0; step < 80; ++step) {
      const double d = 0.128 * 0.1;
      const SE2d mean =
          SE2d::Exp(Eigen::Vector3d(d, 0, 0.01 + p.drift_rad_per_m * d));
      const SE2d noisy(
          mean.x + unit(random) * p.sigma_along_m_per_sqrt_m * std::sqrt(d),
          mean.y + unit(random) * p.sigma_lateral_m_per_sqrt_m * std::sqrt(d),
          mean.theta +
              unit(random) * p.sigma_theta_rad_per_sqrt_m * std::sqrt(d));
      pose = pose * noisy;
    }
    const Eigen::Vector3d e(pose.x - m.mean.x,
                            pose.y - m.mean.y,
                            NormalizeAngle(pose.theta - m.mean.theta));
    scatter += e * e.transpose();
  }
  scatter /= trials;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(scatter(i, i), m.covariance(i, i), 0.1 * m.covariance(i, i))
        << "axis " << i;
  }
}

TEST(WalkMotionParameters, ReadsCalibrateMotionYaml) {
  const std::string folder = testing::TemporaryFolder("motion-yaml");
  const std::string path = folder + "/motion.yaml";
  std::ofstream(path) << "format: stripe-motion/1\nmotion_model:\n"
                         "  speed_scale: 1.3\n  drift_rad_per_m: -0.12\n"
                         "  sigma_along_m_per_sqrt_m: 0.02\n"
                         "fit:\n  rms_y_m: 0.01\n";
  const WalkMotionParameters p = ReadWalkMotionParameters(path);
  EXPECT_DOUBLE_EQ(p.speed_scale, 1.3);
  EXPECT_DOUBLE_EQ(p.drift_rad_per_m, -0.12);
  EXPECT_DOUBLE_EQ(p.sigma_along_m_per_sqrt_m, 0.02);
  EXPECT_DOUBLE_EQ(p.sigma_theta_rad_per_sqrt_m, 0.06);  // default kept
  std::ofstream(path) << "motion_model:\n  speed_scale: -1\n";
  EXPECT_THROW(ReadWalkMotionParameters(path), InputError);
  std::ofstream(path) << "speed_scale: 1\n";
  EXPECT_THROW(ReadWalkMotionParameters(path), InputError);
}

TEST(IntegratedOdometryMotionModel, FollowsOdometryWithAlphaNoise) {
  TimeSeries odometry;
  odometry.columns = {"x", "y", "theta"};
  odometry.values.resize(3, 3);
  odometry.timestamps_ns = {0, kSecond, 2 * kSecond};
  odometry.values << 1, 1, 0.5,                         //
      1 + std::cos(0.5), 1 + std::sin(0.5), 0.5,        //
      1 + std::cos(0.5), 1 + std::sin(0.5), 0.5 + 3.5;  // turn past pi
  OdometryNoise noise;
  const IntegratedOdometryMotionModel model(odometry, noise);
  const RelativeMotion straight = model.MotionBetween(0, kSecond);
  ExpectPoseNear(straight.mean, SE2d(1, 0, 0), 1e-9);
  EXPECT_NEAR(straight.covariance(0, 0), noise.alpha3, 1e-9);
  EXPECT_NEAR(straight.covariance(2, 2), 2 * noise.alpha2, 1e-9);
  const RelativeMotion turn = model.MotionBetween(kSecond, 2 * kSecond);
  EXPECT_NEAR(turn.mean.theta, NormalizeAngle(3.5), 1e-9);
  const RelativeMotion half = model.MotionBetween(0, kSecond / 2);
  ExpectPoseNear(half.mean, SE2d(0.5, 0, 0), 1e-9);
  ExpectPoseNear(
      model.MotionBetween(kSecond, 0).mean, SE2d(1, 0, 0).inverse(), 1e-9);
}

TEST(OdometrySeries, UnwrapsAndDropsRepeatedTimes) {
  std::vector<CarmenOdometry> odometry(3);
  odometry[0].timestamp_ns = 1;
  odometry[0].pose = SE2d(0, 0, 3.1);
  odometry[1].timestamp_ns = 1;
  odometry[2].timestamp_ns = 2;
  odometry[2].pose = SE2d(0, 0, -3.1);
  const TimeSeries series = OdometrySeries(odometry);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_NEAR(series.values(1, 2), 2 * kPi - 3.1, 1e-12);
}

TEST(MakeMotionModel, PicksCommandsOrOdometry) {
  RecordedRun run = testing::MakeSampleRun(3);
  EXPECT_EQ(MakeMotionModel(run, "")->Name(), "walk_command");
  run.odometry = run.groundtruth;
  run.commands.reset();
  EXPECT_EQ(MakeMotionModel(run, "")->Name(), "odometry");
  run.odometry.reset();
  EXPECT_THROW(MakeMotionModel(run, ""), InputError);
}

}  // namespace
}  // namespace stripeslam
