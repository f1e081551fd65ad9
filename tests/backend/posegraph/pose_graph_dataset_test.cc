// The optimizer on the shared benchmark graphs: SE-Sync's certified optima,
// the chi2 optimum from two inits, and the robust mode against false loop
// closures. Skips when ../shared/data is absent; the largest graphs only
// run without sanitizers (they take minutes under ASan).
#include "backend/posegraph/pose_graph_optimizer.h"
#include "frontend/io/pose_graph_file.h"
#include "tests/backend/posegraph/synthetic_pose_graph.h"
#include "tests/support/sanitizers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace stripeslam {
namespace {

using testing::kSanitized;

const std::string kSeSync = "../shared/data/posegraph-2d-sesync/";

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
void ExpectRobust(const std::string& file) {
  PoseGraph2D clean = ReadPoseGraphFile(kSeSync + file);
  const size_t num_true = clean.edges.size();
  PoseGraph2D reference = clean;
  const double clean_chi2 =
      OptimizePoseGraph(PoseGraphOptions(), &reference).final_chi2;
  for (double fraction : {0.2, 0.5}) {
    SCOPED_TRACE(file + " outliers " + std::to_string(fraction));
    PoseGraph2D graph = clean;
    testing::AddFalseLoopClosures(fraction, 2024, &graph);
    PoseGraphOptions options;
    options.robust = true;
    const PoseGraphReport report = OptimizePoseGraph(options, &graph);
    double true_chi2 = 0;
    for (size_t e = 0; e < num_true; ++e) {
      true_chi2 += EdgeChi2(graph, graph.edges[e]);
    }
    EXPECT_NEAR(true_chi2, clean_chi2, 0.01 * clean_chi2);
    EXPECT_GE(report.rejected_loop_closures,
              static_cast<int>(graph.edges.size() - num_true));
  }
}

// CSAIL: the GNC classification keeps 2 false loop closures at 20%, which
// the data snooping removes.
TEST(PoseGraphDatasets, RobustOnCsail) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  ExpectRobust("CSAIL.g2o");
}

TEST(PoseGraphDatasets, RobustOnIntel) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  ExpectRobust("intel.g2o");
}

// The odometry chain of manhattan drifts far: the robust initialization's
// rotation step drops ~5% of the true loop closures (105 at 20% false, 144
// at 50%), which readmission by LoopClosureConsistency brings back. ~11 s.
TEST(PoseGraphDatasets, RobustOnManhattan) {
  if (!Present(kSeSync)) GTEST_SKIP() << "../shared/data not present";
  if (kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  ExpectRobust("manhattan.g2o");
}

}  // namespace
}  // namespace stripeslam
