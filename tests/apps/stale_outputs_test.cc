// `smooth` into an OUT that holds the outputs of an earlier, different run:
// nothing of the old result survives looking current, files that are not
// stripeslam outputs stay, and `export` re-renders the new result.
#include "tests/apps/cli_runner.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

namespace stripeslam::testing {
namespace {

namespace fs = std::filesystem;

// Stripeslam's own output names present in `out` (not result/).
std::set<std::string> PresentOutputs(const std::string& out) {
  std::set<std::string> names;
  for (const char* name : {"map.pgm",
                           "map.yaml",
                           "map.png",
                           "trajectory.csv",
                           "trajectory.tum",
                           "graph.g2o",
                           "points.ply",
                           "calibration.yaml",
                           "report.json"}) {
    if (fs::exists(out + "/" + name)) names.insert(name);
  }
  return names;
}

std::set<std::string> ListedOutputs(const std::string& out) {
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(out + "/report.json"));
  std::set<std::string> names;
  for (const auto& name : report["outputs"]) names.insert(name);
  return names;
}

// A few FLASER messages (no camera, no 3D points).
std::string SmallCarmenLog() {
  std::ostringstream log;
  for (int i = 0; i < 4; ++i) {
    log << "FLASER 180";
    for (int k = 0; k < 180; ++k) log << " " << 2.0 + 0.01 * k;
    log << " " << 0.1 * i << " 0 0 " << 0.1 * i << " 0 0 " << 100 + i
        << " host " << 100 + i << "\n";
  }
  return log.str();
}

TEST(StaleOutputsTest, ACarmenLogAfterACameraRunLeavesNoCameraFiles) {
  const std::vector<std::string> names = ListedSubcommands();
  for (const char* needed : {"simulate", "smooth", "export"}) {
    if (std::find(names.begin(), names.end(), needed) == names.end()) {
      GTEST_SKIP() << "no " << needed << " command yet";
    }
  }
  const std::string folder = TemporaryFolder("stale_outputs");
  const std::string run = folder + "/run";
  const std::string out = folder + "/out";
  const CliResult simulated = RunStripeslam(
      {"simulate", "--scene", "hallway", "--frames", "12", "--out", run});
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  const CliResult camera = RunStripeslam({"smooth", run, "--out", out});
  ASSERT_EQ(camera.exit_code, 0) << camera.err;
  ASSERT_TRUE(fs::exists(out + "/calibration.yaml"));
  ASSERT_TRUE(fs::exists(out + "/points.ply"));
  WriteFile(out + "/notes.txt", "mine");

  const std::string log = folder + "/small.log";
  WriteFile(log, SmallCarmenLog());
  const CliResult laser = RunStripeslam({"smooth", log, "--out", out});
  ASSERT_EQ(laser.exit_code, 0) << laser.err;
  EXPECT_FALSE(fs::exists(out + "/calibration.yaml"));
  EXPECT_FALSE(fs::exists(out + "/points.ply"));
  EXPECT_FALSE(fs::exists(out + "/result/calibration.yaml"));
  EXPECT_EQ(ReadFile(out + "/notes.txt"), "mine");
  EXPECT_EQ(ListedOutputs(out), PresentOutputs(out));
  EXPECT_NE(ReadFile(out + "/result/manifest.json").find("small.log"),
            std::string::npos);

  // export re-renders the laser result; asking for the calibration of a
  // result without one leaves none behind.
  const std::string trajectory = ReadFile(out + "/trajectory.csv");
  const CliResult exported = RunStripeslam({"export", out, "--format", "all"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(ReadFile(out + "/trajectory.csv"), trajectory);
  EXPECT_FALSE(fs::exists(out + "/calibration.yaml"));
  EXPECT_EQ(ListedOutputs(out), PresentOutputs(out));

  // The config's output: section is applied: only these formats, and no
  // earlier file survives beside them.
  const std::string config = folder + "/only_csv.yaml";
  WriteFile(config, "output:\n  formats: \"csv,report\"\n");
  const CliResult only =
      RunStripeslam({"--config", config, "smooth", log, "--out", out});
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_EQ(PresentOutputs(out),
            (std::set<std::string>{"trajectory.csv", "report.json"}));
  EXPECT_EQ(ReadFile(out + "/notes.txt"), "mine");
}

}  // namespace
}  // namespace stripeslam::testing
