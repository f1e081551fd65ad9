#include "tests/backend/posegraph/robust_dataset_check.h"

#include "backend/posegraph/pose_graph_optimizer.h"
#include "frontend/io/pose_graph_file.h"
#include "tests/backend/posegraph/synthetic_pose_graph.h"

#include <gtest/gtest.h>

namespace stripeslam::testing {

void ExpectRobustOnSeSyncGraph(const std::string& file,
                               double outlier_fraction) {
  SCOPED_TRACE(file + " outliers " + std::to_string(outlier_fraction));
  const PoseGraph2D clean = ReadPoseGraphFile(kSeSyncGraphs + file);
  const size_t num_true = clean.edges.size();
  PoseGraph2D reference = clean;
  const double clean_chi2 =
      OptimizePoseGraph(PoseGraphOptions(), &reference).final_chi2;
  PoseGraph2D graph = clean;
  AddFalseLoopClosures(outlier_fraction, 2024, &graph);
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

}  // namespace stripeslam::testing
