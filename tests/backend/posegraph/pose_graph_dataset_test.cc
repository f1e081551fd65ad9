// The optimizer on the shared benchmark graphs: SE-Sync's certified optima,
// the chi2 optimum from two inits, and the robust mode against false loop
// closures. Skips when ../shared/data is absent; the largest graphs only
// run without sanitizers (they take minutes under ASan).
#include "backend/posegraph/pose_graph_optimizer.h"
#include "frontend/io/pose_graph_file.h"
#include "tests/backend/posegraph/robust_dataset_check.h"
#include "tests/support/sanitizers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace stripeslam {
namespace {

using testing::kSanitized;

const std::string kSeSync = testing::kSeSyncGraphs;

bool Present(const std::string& path) { return std::filesystem::exists(path); }

// Rounds to 4 significant digits, as SE-Sync's Table 1 prints f*.
double FourDigits(double value) {
  const double scale = std::pow(10.0, 3 - std::floor(std::log10(value)));
  return std::round(value * scale) / scale;
}

double OptimalChordal(const std::string& file) {
  PoseGraph2D graph = ReadPoseGraphFile(kSeSync + file);
  PoseGraphOptions options;
  options.objective = PoseGraphObjective::kChordal;
  const PoseGraphReport report = OptimizePoseGraph(options, &graph);
  EXPECT_TRUE(report.converged) << file << ": " << report.termination;
  return report.final_chordal;
}

TEST(PoseGraphDatasets, ReachesSeSyncOptimaOnIntelAndCsail) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  EXPECT_DOUBLE_EQ(FourDigits(OptimalChordal("intel.g2o")), 52.35);
  EXPECT_DOUBLE_EQ(FourDigits(OptimalChordal("CSAIL.g2o")), 31.70);
}

// city10000's f* (638.6) is checked by posegraph_benchmark: ~8 s here.
TEST(PoseGraphDatasets, ReachesSeSyncOptimumOnManhattan) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  EXPECT_NEAR(OptimalChordal("manhattan.g2o"), 6431.4, 0.05);
}

// The chi2 optimum is the same from the chordal and the odometry init, and
// LM started again from it finds nothing better.
void ExpectChi2Optimum(const std::string& path, bool compare_odometry) {
  PoseGraph2D graph = ReadPoseGraphFile(path);
  PoseGraphOptions options;
  const PoseGraphReport report = OptimizePoseGraph(options, &graph);
  EXPECT_TRUE(report.converged) << path;
  PoseGraphOptions again;
  again.init = PoseGraphInit::kFromFile;
  const PoseGraphReport rerun = OptimizePoseGraph(again, &graph);
  EXPECT_NEAR(rerun.final_chi2, report.final_chi2, 1e-6 * report.final_chi2);
  if (compare_odometry) {
    PoseGraph2D from_odometry = ReadPoseGraphFile(path);
    options.init = PoseGraphInit::kOdometry;
    const PoseGraphReport odometry = OptimizePoseGraph(options, &from_odometry);
    EXPECT_NEAR(
        odometry.final_chi2, report.final_chi2, 1e-6 * report.final_chi2);
  }
}

TEST(PoseGraphDatasets, Chi2OptimumOnIntelAndIllConditionedIntel) {
  const std::string carlone =
      "../shared/data/posegraph-2d-carlone/input_INTEL_g2o.g2o";
  if (!Present(kSeSync) || !Present(carlone)) {
    GTEST_SKIP() << "../shared/data not present";
  }
  ExpectChi2Optimum(kSeSync + "intel.g2o", /*compare_odometry=*/true);
  // Odometry chaining does not reach the basin of this one; chordal does.
  ExpectChi2Optimum(carlone, /*compare_odometry=*/false);
}

// Robust mode with false loop closures making up 20% and 50% of all loop
// closures: the true edges' chi2 stays within 1% of the clean optimum.
// manhattan has its own binaries (robust_manhattan_{20,50}_test.cc).
// CSAIL: the GNC classification keeps 2 false loop closures at 20%, which
// the data snooping removes.
TEST(PoseGraphDatasets, RobustOnCsail) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  testing::ExpectRobustOnSeSyncGraph("CSAIL.g2o", 0.2);
  testing::ExpectRobustOnSeSyncGraph("CSAIL.g2o", 0.5);
}

TEST(PoseGraphDatasets, RobustOnIntel) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  testing::ExpectRobustOnSeSyncGraph("intel.g2o", 0.2);
  testing::ExpectRobustOnSeSyncGraph("intel.g2o", 0.5);
}

}  // namespace
}  // namespace stripeslam
