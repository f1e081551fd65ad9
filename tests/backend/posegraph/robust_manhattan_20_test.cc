// Robust mode on manhattan with 20% false loop closures, in its own test
// binary (~10 s each; the 20% and 50% cases were one 20 s test). The
// odometry chain of manhattan drifts far: the robust initialization's
// rotation step drops ~5% of the true loop closures (105 at 20% false, 144
// at 50%), which readmission by LoopClosureConsistency brings back.
#include "tests/backend/posegraph/robust_dataset_check.h"
#include "tests/support/sanitizers.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace stripeslam {
namespace {

TEST(PoseGraphDatasets, RobustOnManhattan20PercentFalse) {
  if (!std::filesystem::exists(testing::kSeSyncGraphs)) {
    GTEST_SKIP() << "../shared/data not present";
  }
  if (testing::kSanitized) GTEST_SKIP() << "too slow under sanitizers";
  testing::ExpectRobustOnSeSyncGraph("manhattan.g2o", 0.20);
}

}  // namespace
}  // namespace stripeslam
