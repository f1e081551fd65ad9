#include "backend/stripe_slam/stripe_smoother.h"

#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace stripeslam
