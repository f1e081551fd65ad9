// `stripeslam export OUT`, run as a program (STRIPESLAM_BINARY, set by the
// test registration) on a result folder written by WriteSmoothingOutputs.
#include "backend/output/output_writer.h"
#include "backend/output/saved_result.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

class ExportCommandTest : public testing::Test {
 protected:
  void SetUp() override {
    const char* binary = std::getenv("STRIPESLAM_BINARY");
    if (binary == nullptr || !fs::exists(binary)) {
      GTEST_SKIP() << "STRIPESLAM_BINARY not built";
    }
    binary_ = binary;
    out_ = fs::temp_directory_path() /
           ("stripeslam_export_" +
            std::string(
                testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(out_);
  }
  void TearDown() override {
    if (!out_.empty()) fs::remove_all(out_);
  }
  int Run(const std::string& arguments) {
    const std::string command =
        binary_ + " --quiet export " + arguments + " >/dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static SmoothingResult SmallResult() {
    SmoothingResult result;
    result.input = "unit";
    for (int k = 0; k < 10; ++k) {
      StampedPose pose{int64_t{1000} * k, SE2d(0.1 * k, 0.0, 0.0)};
      result.trajectory.push_back(pose);
      MapScan scan;
      scan.world_from_base = pose.world_from_base;
      scan.hits_in_base = {Eigen::Vector2f(1.0f, 0.5f),
                           Eigen::Vector2f(1.0f, -0.5f)};
      scan.points_in_base = {Eigen::Vector3f(1.0f, 0.5f, 0.1f)};
      result.scans.push_back(scan);
    }
    result.initial_trajectory = result.trajectory;
    result.report = {{"frames", 10}};
    return result;
  }

  std::string binary_;
  fs::path out_;
};

TEST_F(ExportCommandTest, ReRendersFromTheSavedResult) {
  OutputOptions options;
  options.resolution_meters = 0.1;
  WriteSmoothingOutputs(SmallResult(), out_.string(), options);
  fs::remove(out_ / "map.pgm");
  fs::remove(out_ / "points.ply");
  // Defaults come from the saved render options (0.1 m here).
  EXPECT_EQ(Run(out_.string() + " --format pgm"), 0);
  ASSERT_TRUE(fs::exists(out_ / "map.pgm"));
  EXPECT_DOUBLE_EQ(
      YAML::LoadFile((out_ / "map.yaml").string())["resolution"].as<double>(),
      0.1);
  EXPECT_EQ(Run(out_.string() + " --format pgm,ply --resolution 0.02"), 0);
  EXPECT_DOUBLE_EQ(
      YAML::LoadFile((out_ / "map.yaml").string())["resolution"].as<double>(),
      0.02);
  EXPECT_TRUE(fs::exists(out_ / "points.ply"));
  // The saved state is not rewritten by export.
  EXPECT_EQ(ReadSavedManifest(out_.string())["render"]["resolution_meters"],
            0.1);
}

TEST_F(ExportCommandTest, BadArgumentsAndMissingResults) {
  EXPECT_EQ(Run(out_.string()), 1);  // nothing saved there
  WriteSmoothingOutputs(SmallResult(), out_.string(), OutputOptions());
  EXPECT_EQ(Run(out_.string() + " --format jpeg"), 2);
  EXPECT_EQ(Run(out_.string() + " --resolution 0.001"), 2);
  EXPECT_EQ(Run(out_.string()), 0);
}

}  // namespace
}  // namespace stripeslam
