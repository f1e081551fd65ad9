#include "backend/stripe_slam/stripe_smoother.h"

#include "backend/evaluation/groundtruth_metric.h"
#include "frontend/geometry/angle.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/io/time_series_smoothing.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"
#include "tests/support/sanitizers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <string>

namespace stripeslam {
namespace {

using testing::kSanitized;

// A simulated run of `frames` frames in a fresh temporary folder; returns
// the run's folder (its true calibration is beside it, FOLDER.truth.yaml).
std::string SimulatedRun(const std::string& name,
                         const std::string& scene,
                         uint64_t seed,
                         int frames) {
  const std::string folder = testing::TemporaryFolder(name) + "/run";
  SimulationOptions options;
  options.scene = scene;
  options.seed = seed;
  options.frames = frames;
  SimulateRun(options, folder);
  return folder;
}

// A result's calibration.yaml (written beside the run) and its laser plane.
CalibrationFile EstimatedCalibration(const SmoothingResult& result,
                                     const std::string& folder) {
  const std::string path = folder + "/../estimate.yaml";
  std::ofstream(path) << *result.calibration_yaml;
  return ReadCalibrationFile(path);
}
LaserPlaned EstimatedPlane(const SmoothingResult& result,
                           const std::string& folder) {
  return *EstimatedCalibration(result, folder).values.laser_plane;
}

double AngleBetween(const LaserPlaned& a, const LaserPlaned& b) {
  return std::acos(std::min(1.0, a.normal.dot(b.normal)));
}

TEST(StripeSmoother, AllImagesUndecodableIsAClearError) {
  const std::string run =
      testing::WriteSampleRun(testing::TemporaryFolder("undecodable"), 4);
  for (int i = 0; i < 4; ++i) {
    std::ofstream(run + "/cam0/data/frame" + std::to_string(i) + ".png")
        << "junk";
  }
  try {
    SmoothRecordedRun(run, StripeSmoothingOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no usable frame"), std::string::npos);
  }
}

TEST(StripeSmoother, SmoothsAShortSimulatedRunOneRowPerFrame) {
  const std::string folder = SimulatedRun("smoother-sim", "hallway", 5, 60);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 2;
  smoothing.loop_closure = false;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  const RecordedRun run = ReadRecordedRun(folder, true);
  EXPECT_EQ(result.trajectory.size(), run.frames.size());
  for (size_t i = 1; i < result.trajectory.size(); ++i) {
    EXPECT_LT(result.trajectory[i - 1].timestamp_ns,
              result.trajectory[i].timestamp_ns);
  }
  ASSERT_TRUE(result.calibration_yaml.has_value());
  EXPECT_NE(result.calibration_yaml->find("laser_plane"), std::string::npos);
  EXPECT_EQ(result.scans.size(), result.trajectory.size());
  size_t hits = 0;
  for (const auto& scan : result.scans) hits += scan.hits_in_base.size();
  EXPECT_GT(hits, 1000u);
  // Every refined parameter stays within its bounds (three prior sigmas).
  const double scale = result.report["calibration"]["odometry_scale"];
  const double bound = 3 * smoothing.prior_odometry_scale + 1e-9;
  EXPECT_GT(scale, 1 - bound);
  EXPECT_LT(scale, 1 + bound);
}

// Texture features: off, none enter the joint rounds; on, the
// frame pairs of a hallway track the floor's or the walls' texture into
// them (the walls fill the view), between consecutive frames or
// consecutive keyframes' anchors.
struct TextureCase {
  std::string name;
  std::string report_key;  // report.json's entry
  int floor_features = 0;
  int wall_features = 0;
  std::string wall_feature_pairs = "frames";
  int min_pairs = 0;  // of the 60 frames' 59 pairs (9 keyframe pairs)
  int min_features_per_pair = 0;
};

// ctest lists the case by its name.
void PrintTo(const TextureCase& c, std::ostream* os) { *os << c.name; }

class TextureFeatures : public ::testing::TestWithParam<TextureCase> {};

TEST_P(TextureFeatures, EnterTheJointRoundsWhenAsked) {
  const TextureCase& c = GetParam();
  const std::string folder =
      SimulatedRun("smoother-texture-" + c.name, "hallway", 404, 60);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 1;
  smoothing.loop_closure = false;
  smoothing.floor_features = 0;
  smoothing.wall_features = 0;
  const SmoothingResult off = SmoothRecordedRun(folder, smoothing);
  EXPECT_EQ(off.report[c.report_key]["features"], 0);
  smoothing.floor_features = c.floor_features;
  smoothing.wall_features = c.wall_features;
  smoothing.wall_feature_pairs = c.wall_feature_pairs;
  const SmoothingResult on = SmoothRecordedRun(folder, smoothing);
  const int pairs = on.report[c.report_key]["frame_pairs"];
  const int features = on.report[c.report_key]["features"];
  const int per_pair = std::max(c.floor_features, c.wall_features);
  EXPECT_GE(pairs, c.min_pairs);
  EXPECT_LE(features, per_pair * pairs);
  EXPECT_GE(features, c.min_features_per_pair * pairs);
  EXPECT_EQ(on.trajectory.size(), off.trajectory.size());
}

INSTANTIATE_TEST_SUITE_P(
    StripeSmoother,
    TextureFeatures,
    ::testing::Values(
        TextureCase{"floor", "floor_features", 10, 0, "frames", 11, 4},
        TextureCase{"walls", "wall_features", 0, 10, "frames", 41, 6},
        TextureCase{
            "walls_keyframes", "wall_features", 0, 10, "keyframes", 6, 6}),
    [](const ::testing::TestParamInfo<TextureCase>& info) {
      return info.param.name;
    });

// The joint rounds must straighten odometry, not bend it: on a hallway the
// walls fix the heading and the side-to-side position, so the drift per
// metre must drop and the ATE must not grow. (Before keyframes got their
// own poses, floor points were kept out of the wall points and the
// odometry residual became scale-free, the joint poses were 1.5-3x worse
// than odometry on such runs.) Seed 44's laser meets the floor, so the
// calibration is anchored; 16 s of walking.
TEST(StripeSmoother, JointPosesBeatOdometryOnAHallway) {
  if (kSanitized) GTEST_SKIP() << "an accuracy check: too slow under ASan";
  const std::string folder = SimulatedRun("smoother-hall", "hallway", 44, 240);
  StripeSmoothingOptions smoothing;
  smoothing.loop_closure = false;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  const std::vector<StampedPose> truth =
      ReadGroundTruthCsv(folder + "/groundtruth/data.csv");
  const GroundTruthMetric joint =
      EvaluateAgainstGroundTruth(result.trajectory, truth);
  const GroundTruthMetric odometry =
      EvaluateAgainstGroundTruth(result.initial_trajectory, truth);
  std::printf("joint ATE %.4f m RPE %.4f; odometry ATE %.4f m RPE %.4f\n",
              joint.ate_rmse_meters,
              joint.rpe_per_meter,
              odometry.ate_rmse_meters,
              odometry.rpe_per_meter);
  EXPECT_LT(joint.rpe_per_meter, 0.75 * odometry.rpe_per_meter);
  EXPECT_LT(joint.ate_rmse_meters, odometry.ate_rmse_meters);
}

// Floor hits pin the laser plane before any pose is known: with no joint
// rounds at all, the plane the smoother reports is the floor fit, and it
// must be far closer to the simulator's true plane than the nominal one.
// Seed 18's true plane tilts down (normal z 0.104 vs nominal 0.070), so the
// stripe meets the floor within range; seeds whose laser tilts up have no
// floor hits and keep the prior (not tested here).
TEST(StripeSmoother, FloorHitsRecoverThePerturbedLaserPlane) {
  const std::string folder = SimulatedRun("smoother-floor", "loop", 18, 100);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 0;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  ASSERT_TRUE(result.calibration_yaml.has_value());
  const LaserPlaned estimate = EstimatedPlane(result, folder);
  const LaserPlaned truth =
      *ReadCalibrationFile(folder + ".truth.yaml").values.laser_plane;
  const LaserPlaned nominal = ReadRecordedRun(folder, true).laser.plane;
  EXPECT_GT(result.report["floor_search"]["inliers"].get<int>(), 500);
  EXPECT_LT(AngleBetween(estimate, truth), DegreesToRadians(0.5));
  EXPECT_LT(AngleBetween(estimate, truth), 0.5 * AngleBetween(nominal, truth));
  // The offset d is not asserted: the floor fixes d relative to the
  // camera's height, i.e. only together with the body-height bias.
  EXPECT_LT(std::abs(estimate.d - truth.d), 2 * smoothing.prior_plane_offset_m);
}

// A shallow laser meets the floor far away, where the floor hits are only
// a few percent of the rays that reach the floor: seed 101's true plane
// (normal z 0.029 vs nominal 0.070) gives 13 % on this hallway. Three
// independent RANSAC draws rarely all hit the floor then, and the search
// used to find nothing and keep the nominal plane, 2.9 degrees off.
TEST(StripeSmoother, FloorHitsFoundWhenTheLaserMeetsTheFloorFarAway) {
  const std::string folder =
      SimulatedRun("smoother-far-floor", "hallway", 101, 100);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 0;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  const int candidates = result.report["floor_search"]["candidates"];
  const int inliers = result.report["floor_search"]["inliers"];
  EXPECT_GT(inliers, 500);
  ASSERT_LT(inliers, 0.2 * candidates)
      << "the run no longer has a far floor: pick a shallower seed";
  ASSERT_TRUE(result.calibration_yaml.has_value());
  const LaserPlaned estimate = EstimatedPlane(result, folder);
  const LaserPlaned truth =
      *ReadCalibrationFile(folder + ".truth.yaml").values.laser_plane;
  const LaserPlaned nominal = ReadRecordedRun(folder, true).laser.plane;
  EXPECT_LT(AngleBetween(estimate, truth), 0.35 * AngleBetween(nominal, truth));
}

// ground0's readings (2 mm and 0.3 degrees of noise a sample at 30 Hz in
// the simulator) are smoothed column by column before use: the fit comes
// closer to the noise-free body attitude than the readings (the walk's
// bob is slow next to the rate), and the report lists the windows.
TEST(StripeSmoother, SmoothsTheGroundReadings) {
  const std::string folder =
      testing::TemporaryFolder("smoother-ground") + "/run";
  SimulationOptions options;
  options.scene = "loop";
  options.seed = 31;
  options.frames = 100;
  options.quiet = true;
  SimulationTruth truth;
  SimulateRun(options, folder, &truth);
  const TimeSeries readings = *ReadRecordedRun(folder).ground;
  const TimeSeries smoothed =
      SmoothTimeSeriesAdaptively(readings, kAutoSmoothingHalfWindows);
  ASSERT_EQ(truth.ground_noise_free.size(), readings.size());
  for (int c = 0; c < readings.num_columns(); ++c) {
    const Eigen::VectorXd exact = truth.ground_noise_free.values.col(c);
    const double raw = (readings.values.col(c) - exact).norm();
    const double fit = (smoothed.values.col(c) - exact).norm();
    std::printf("%s: error %.3g -> %.3g (RMS)\n",
                readings.columns[c].c_str(),
                raw / std::sqrt(readings.size()),
                fit / std::sqrt(readings.size()));
    EXPECT_LT(fit, 0.8 * raw) << readings.columns[c];
  }

  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 0;
  smoothing.loop_closure = false;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  const nlohmann::json& windows = result.report["ground_smoothing_seconds"];
  ASSERT_EQ(windows.size(), 3u);
  for (const auto& [column, seconds] : windows.items()) {
    EXPECT_GT(seconds.get<double>(), 0) << column;
  }
  smoothing.ground_smoothing_seconds = 0;
  const SmoothingResult off = SmoothRecordedRun(folder, smoothing);
  for (const auto& [column, seconds] :
       off.report["ground_smoothing_seconds"].items()) {
    EXPECT_EQ(seconds.get<double>(), 0) << column;
  }
}

// The covariance in calibration.yaml marginalizes the poses and the
// odometry block. Walls seen from several distances fix only the ratio of
// the plane offset d to the odometry scale, and the floor only the ratio
// of d to the camera's height: the run's scale as a whole is held by the
// priors on the odometry scale (1 %) and the body height (1 cm of ~0.3 m),
// so d cannot be known better than d / sqrt(1 / 0.01^2 + (0.3 / 0.01)^2),
// 0.96 % of d. With poses and odometry held and every point independent
// it was reported smaller than that: 0.12 mm here (0.79 mm now), 0.06-0.10
// mm on 600-frame runs.
TEST(StripeSmoother, PlaneOffsetSigmaIncludesTheRunsScale) {
  if (kSanitized) GTEST_SKIP() << "200 frames: too slow under ASan";
  const std::string folder = SimulatedRun("smoother-sigma", "loop", 31, 200);
  const StripeSmoothingOptions smoothing;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  ASSERT_TRUE(result.calibration_yaml.has_value());
  const CalibrationFile calibration = EstimatedCalibration(result, folder);
  ASSERT_TRUE(calibration.values.laser_plane_std.has_value());
  const double d = calibration.values.laser_plane->d;
  std::printf("plane offset sigma %.3f mm\n",
              1e3 * (*calibration.values.laser_plane_std)(2));
  const double scale_sigma =
      1 / std::sqrt(std::pow(smoothing.prior_odometry_scale, -2) +
                    std::pow(0.3 / smoothing.prior_ground_height_m, 2));
  EXPECT_GT((*calibration.values.laser_plane_std)(2),
            0.8 * std::abs(d) * scale_sigma);
  // ... and it is still the data's: well inside the prior.
  EXPECT_LT((*calibration.values.laser_plane_std)(2),
            0.5 * smoothing.prior_plane_offset_m);
  // The odometry scale shares that gauge: its sigma in report.json cannot
  // be below the run's scale sigma, nor above its own prior's; an entry is
  // listed as constrained by data exactly when its sigma is below half the
  // prior's.
  const nlohmann::json& odometry = result.report["calibration"];
  ASSERT_TRUE(odometry.contains("odometry_std"));
  const double scale_std = odometry["odometry_std"]["odometry_scale"];
  std::printf("odometry scale sigma %.4f, constrained by data: %s\n",
              scale_std,
              odometry["odometry_constrained_by_data"].dump().c_str());
  EXPECT_GT(scale_std, 0.8 * scale_sigma);
  EXPECT_LE(scale_std, smoothing.prior_odometry_scale * (1 + 1e-9));
  const std::map<std::string, double> priors = {
      {"odometry_scale", smoothing.prior_odometry_scale},
      {"heading_drift_rad_per_m", smoothing.prior_heading_drift_rad_per_m},
      {"yaw_gain_correction", smoothing.prior_yaw_gain},
      {"lateral_drift_m_per_m", smoothing.prior_lateral_drift_m_per_m}};
  ASSERT_EQ(odometry["odometry_std"].size(), priors.size());
  for (const auto& [name, prior] : priors) {
    const double sigma = odometry["odometry_std"][name];
    bool listed = false;
    for (const auto& entry : odometry["odometry_constrained_by_data"]) {
      listed |= entry.get<std::string>() == name;
    }
    EXPECT_EQ(listed, sigma < 0.5 * prior) << name << " sigma " << sigma;
  }
  // Floor hits fix the plane's offset relative to the camera's height over
  // the floor, so the two are tied (a higher body-height bias means a
  // lower camera and a smaller offset); the list keeps the strong pairs,
  // strongest first.
  const nlohmann::json& pairs = odometry["strongly_correlated"];
  std::printf("strongly correlated: %s\n", pairs.dump().c_str());
  bool offset_and_height = false;
  double previous = 1;
  for (const auto& pair : pairs) {
    const double rho = pair["correlation"];
    EXPECT_GE(std::abs(rho), 0.8);
    EXPECT_LE(std::abs(rho), previous);
    EXPECT_NE(pair["a"], pair["b"]);
    previous = std::abs(rho);
    offset_and_height |= pair["a"] == "laser_plane.d" &&
                         pair["b"] == "ground_bias.body_height" && rho < 0;
  }
  EXPECT_TRUE(offset_and_height);
}

// The range limit holds at the refined calibration, not the nominal one.
// Seed 101's true plane is shallower than the nominal (normal z 0.029 vs
// 0.070): at the nominal plane its room points lie half as far again as
// they are (1.25 m for 0.83 m): a cut there kept 796 of 4,658 map points
// over these 60 frames.
TEST(StripeSmoother, RangeLimitHoldsAtTheRefinedCalibration) {
  const std::string folder = SimulatedRun("smoother-range", "rooms", 101, 60);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 0;
  smoothing.loop_closure = false;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  size_t points = 0;
  for (const auto& scan : result.scans) {
    for (const auto& p : scan.points_in_base) {
      EXPECT_LE(p.head<2>().norm(), smoothing.max_range_m + 1e-6);
    }
    points += scan.points_in_base.size();
  }
  std::printf("%zu points in %zu scans\n", points, result.scans.size());
  EXPECT_GT(points, 40 * result.scans.size());
}

// The incremental pass solves a few seconds at a time against a held past,
// and the odometry block (scale, drifts, yaw gain) is shared by all of it.
// Seed 203's walk turns 13.9 % faster than commanded: the corner at 13 s
// shows it, and the straight after it must not pull the yaw gain back to
// its prior (the past's odometry residuals stay in every window; without
// them the pass ended at -0.002 here, with them at 0.056).
TEST(StripeSmoother, IncrementalPassRemembersTheTurnGainAfterTheTurn) {
  if (kSanitized) GTEST_SKIP() << "an accuracy check: too slow under ASan";
  const std::string folder =
      SimulatedRun("smoother-turn-gain", "loop", 203, 360);
  const double true_gain =
      YAML::LoadFile(folder + ".truth.yaml")["simulation"]["turn_gain"]
          .as<double>();
  ASSERT_GT(true_gain, 1.1) << "pick a seed whose walk turns faster";
  const SmoothingResult result = SmoothRecordedRun(folder, {});
  ASSERT_TRUE(result.report["incremental_pass"].get<bool>());
  const double estimated =
      result.report["incremental_odometry"]["yaw_gain_correction"];
  EXPECT_GT(estimated, 0.3 * (true_gain - 1));
  EXPECT_LT(estimated, 1.5 * (true_gain - 1));
}

// A laser fixed to the body (laser0 frame: body) while the head moves the
// camera: the stripe is where the camera's ray meets a plane that does not
// move with it, so the geometry runs through the chain twice, and a joint
// reading's error moves a point along its ray (range^2 / baseline times
// the error) instead of turning the scan. Seed 31's loop, 300 frames.
struct BodyLaserRun {
  GroundTruthMetric metric;
  double plane_angle = 0, plane_offset = 0;
  nlohmann::json joint_smoothing;
};

BodyLaserRun SmoothBodyLaserRun(const std::string& name,
                                double joint_noise_radians,
                                const StripeSmoothingOptions& smoothing) {
  const std::string folder = testing::TemporaryFolder(name) + "/run";
  SimulationOptions options;
  options.scene = "loop";
  options.seed = 31;
  options.frames = 300;
  options.laser_frame = "body";
  options.joint_noise_radians = joint_noise_radians;
  options.quiet = true;
  SimulateRun(options, folder);
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  BodyLaserRun run;
  run.metric = EvaluateAgainstGroundTruth(
      result.trajectory, ReadGroundTruthCsv(folder + "/groundtruth/data.csv"));
  const LaserPlaned truth =
      *ReadCalibrationFile(folder + ".truth.yaml").values.laser_plane;
  const LaserPlaned estimate = EstimatedPlane(result, folder);
  run.plane_angle = AngleBetween(truth, estimate);
  run.plane_offset = estimate.d - truth.d;
  run.joint_smoothing = result.report["joint_smoothing_seconds"];
  std::printf(
      "%s: ATE %.4f m, plane %.3f deg and %+.2f mm off, joint "
      "smoothing %s\n",
      name.c_str(),
      run.metric.ate_rmse_meters,
      run.plane_angle * 180 / M_PI,
      1e3 * run.plane_offset,
      run.joint_smoothing.dump().c_str());
  return run;
}

// With exact joint readings the body laser maps as well as a head laser
// (this run with the head laser: ATE 0.026 m, plane 0.05 deg, 1.5 mm).
TEST(StripeSmoother, BodyMountedLaserWithExactJoints) {
  if (kSanitized) GTEST_SKIP() << "an accuracy check: too slow under ASan";
  const BodyLaserRun run = SmoothBodyLaserRun("body-laser-exact", 0, {});
  EXPECT_LT(run.metric.ate_rmse_meters, 0.03);
  EXPECT_LT(run.plane_angle, DegreesToRadians(0.2));
  EXPECT_LT(std::abs(run.plane_offset), 0.0025);
}

// With the simulator's 0.2 degree joint noise the readings must be smoothed
// ("auto" does it for a body laser only): unsmoothed, the noise puts
// centimetres on every point and pulls the plane off. On the loops of seeds
// 31, 73, 102 and 104 smoothing cut the plane's offset error to 0.18-0.40
// of the raw one and its angle error to 0.16-0.55; the ATE to 0.61-0.89,
// as the walk's own errors remain.
TEST(StripeSmoother, BodyMountedLaserSmoothsNoisyJoints) {
  if (kSanitized) GTEST_SKIP() << "an accuracy check: too slow under ASan";
  StripeSmoothingOptions off;
  off.joint_smoothing_seconds = 0;
  const BodyLaserRun raw =
      SmoothBodyLaserRun("body-laser-raw", DegreesToRadians(0.2), off);
  const BodyLaserRun smoothed =
      SmoothBodyLaserRun("body-laser-auto", DegreesToRadians(0.2), {});
  ASSERT_EQ(smoothed.joint_smoothing.size(), 3u);
  for (const auto& [joint, seconds] : smoothed.joint_smoothing.items()) {
    EXPECT_GT(seconds.get<double>(), 0.1) << joint;
  }
  EXPECT_LT(std::abs(smoothed.plane_offset), 0.5 * std::abs(raw.plane_offset));
  EXPECT_LT(smoothed.plane_angle, 0.6 * raw.plane_angle);
  EXPECT_LT(smoothed.metric.ate_rmse_meters, 0.8 * raw.metric.ate_rmse_meters);
}

}  // namespace
}  // namespace stripeslam
