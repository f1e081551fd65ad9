#include "tests/apps/cli_runner.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace stripeslam::testing {
namespace {

class ConfigCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = TemporaryFolder(
        std::string("config_command_test-") +
        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = folder_ + "/" + name;
    WriteFile(path, text);
    return path;
  }
  std::string folder_;
};

TEST_F(ConfigCommandTest, DefaultsAreOneYamlDocumentThatPassesTheCheck) {
  const CliResult defaults = RunStripeslam({"config", "--defaults"});
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const YAML::Node root = YAML::Load(defaults.out);
  ASSERT_TRUE(root.IsMap());
  for (const char* section : {"stripe_slam", "laser_slam", "output"}) {
    ASSERT_TRUE(root[section] && root[section].IsMap()) << section;
    EXPECT_GT(root[section].size(), 3u) << section;
  }
  EXPECT_TRUE(root["laser_slam"]["grid"].IsMap());
  const std::string path = Write("defaults.yaml", defaults.out);
  const CliResult check = RunStripeslam({"config", "--check", path});
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

TEST_F(ConfigCommandTest, AnEmptyFileAndASubsetAreValid) {
  EXPECT_EQ(
      RunStripeslam({"config", "--check", Write("empty.yaml", "")}).exit_code,
      0);
  const std::string subset =
      Write("subset.yaml",
            "stripe_slam:\n  em_iterations: 3\nlaser_slam:\n  grid:\n"
            "    sigma_meters: 0.1\noutput:\n  formats: \"csv,tum\"\n");
  const CliResult check = RunStripeslam({"config", "--check", subset});
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

struct BadConfig {
  const char* text;
  const char* expected_in_message;  // besides file:line
  int line;
};

TEST_F(ConfigCommandTest, RejectsBadFilesWithFileAndLine) {
  const BadConfig cases[] = {
      {"stripe_slam:\n  em_iterations: 3\n  em_iteratons: 4\n",
       "stripe_slam.em_iteratons",
       3},
      {"laser_slam:\n  grid:\n    sigma_meters: 0.1\n    sigma: 2\n",
       "laser_slam.grid.sigma",
       4},
      {"output:\n  resolution_meters: fine\n", "output.resolution_meters", 2},
      {"stripe_slam:\n  loop_closure: maybe\n", "loop_closure", 2},
      {"stripe_slam:\n  em_iterations: 2.5\n", "em_iterations", 2},
      {"stripe_slam:\n  min_quality: .nan\n", "min_quality", 2},
      {"stripe_slam:\n  wall_feature_pairs: scans\n",
       "wall_feature_pairs must be frames|keyframes",
       0},
      {"output:\n  max_range_meters: .inf\n", "max_range_meters", 2},
      {"optimizer:\n  x: 1\n", "optimizer", 1},
      {"stripe_slam: [1, 2]\n", "stripe_slam", 1},
      {"stripe_slam:\n  em_iterations: [3\n", "YAML", 0},
      {"output:\n  formats: \"csv,jpeg\"\n", "jpeg", 0},
      {"- just\n- a list\n", "mapping", 1},
  };
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> commands;
  for (const BadConfig& bad : cases) {
    paths.push_back(
        Write("bad" + std::to_string(paths.size()) + ".yaml", bad.text));
    commands.push_back({"config", "--check", paths.back()});
  }
  const std::vector<CliResult> checks = RunStripeslamBatch(commands);
  for (size_t i = 0; i < paths.size(); ++i) {
    const BadConfig& bad = cases[i];
    const std::string& path = paths[i];
    const CliResult& check = checks[i];
    EXPECT_EQ(check.exit_code, 1) << bad.text;
    const std::string where =
        bad.line > 0 ? path + ":" + std::to_string(bad.line) + ":" : path;
    EXPECT_NE(check.err.find(where), std::string::npos)
        << "expected " << where << " in: " << check.err;
    EXPECT_NE(check.err.find(bad.expected_in_message), std::string::npos)
        << check.err;
  }
}

TEST_F(ConfigCommandTest, MissingOrWrongKindOfFileIsBadInput) {
  const CliResult missing =
      RunStripeslam({"config", "--check", folder_ + "/absent.yaml"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("absent.yaml"), std::string::npos);
  const CliResult folder = RunStripeslam({"config", "--check", folder_});
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_NE(folder.err.find(folder_), std::string::npos);
}

TEST_F(ConfigCommandTest, UsesTheGlobalConfigFlag) {
  const std::string bad = Write("bad.yaml", "stripe_slam:\n  nope: 1\n");
  EXPECT_EQ(RunStripeslam({"--config", bad, "config"}).exit_code, 1);
  const std::string good =
      Write("good.yaml", "stripe_slam:\n  em_iterations: 2\n");
  EXPECT_EQ(RunStripeslam({"--config", good, "config"}).exit_code, 0);
}

TEST_F(ConfigCommandTest, UsageErrors) {
  EXPECT_EQ(RunStripeslam({"config"}).exit_code, 2);
  EXPECT_EQ(
      RunStripeslam({"config", "--defaults", "--check", Write("x.yaml", "")})
          .exit_code,
      2);
}

}  // namespace
}  // namespace stripeslam::testing
