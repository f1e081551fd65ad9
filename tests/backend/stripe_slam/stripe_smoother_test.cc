#include "backend/stripe_slam/stripe_smoother.h"

#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace stripeslam {
namespace {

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
  const std::string folder = testing::TemporaryFolder("smoother-sim") + "/run";
  SimulationOptions options;
  options.scene = "hallway";
  options.seed = 5;
  options.frames = 60;
  SimulateRun(options, folder);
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
  EXPECT_GT(scale, 0.84);
  EXPECT_LT(scale, 1.16);
}

// Floor hits pin the laser plane before any pose is known: with no joint
// rounds at all, the plane the smoother reports is the floor fit, and it
// must be far closer to the simulator's true plane than the nominal one.
// Seed 18's true plane tilts down (normal z 0.104 vs nominal 0.070), so the
// stripe meets the floor within range; seeds whose laser tilts up have no
// floor hits and keep the prior (not tested here).
TEST(StripeSmoother, FloorHitsRecoverThePerturbedLaserPlane) {
  const std::string folder =
      testing::TemporaryFolder("smoother-floor") + "/run";
  SimulationOptions options;
  options.scene = "loop";
  options.seed = 18;
  options.frames = 100;
  SimulateRun(options, folder);
  StripeSmoothingOptions smoothing;
  smoothing.em_iterations = 0;
  const SmoothingResult result = SmoothRecordedRun(folder, smoothing);
  ASSERT_TRUE(result.calibration_yaml.has_value());
  const std::string estimate_path = folder + "/../estimate.yaml";
  std::ofstream(estimate_path) << *result.calibration_yaml;
  const LaserPlaned estimate =
      *ReadCalibrationFile(estimate_path).values.laser_plane;
  const LaserPlaned truth =
      *ReadCalibrationFile(folder + ".truth.yaml").values.laser_plane;
  const LaserPlaned nominal = ReadRecordedRun(folder, true).laser.plane;
  const auto angle = [](const LaserPlaned& a, const LaserPlaned& b) {
    return std::acos(std::min(1.0, a.normal.dot(b.normal)));
  };
  EXPECT_GT(result.report["floor_search"]["inliers"].get<int>(), 500);
  EXPECT_LT(angle(estimate, truth), DegreesToRadians(0.5));
  EXPECT_LT(angle(estimate, truth), 0.5 * angle(nominal, truth));
  // The offset d is not asserted: the floor fixes d relative to the
  // camera's height, i.e. only together with the body-height bias.
  EXPECT_LT(std::abs(estimate.d - truth.d), 2 * smoothing.prior_plane_offset_m);
}

}  // namespace
}  // namespace stripeslam
