#include "backend/posegraph/loop_closure_consistency.h"

#include "backend/posegraph/gnc_weights.h"
#include "backend/posegraph/pose_graph_optimizer.h"
#include "tests/backend/posegraph/synthetic_pose_graph.h"

#include <gtest/gtest.h>

namespace stripeslam {
namespace {

// The odometry chain of a square-loop graph, solved (the chain's poses),
// and the loop closures it leaves out: the true ones, then false ones.
struct ChainAndLoops {
  PoseGraph2D chain;
  std::vector<PoseGraphEdge> true_loops, false_loops;
};

ChainAndLoops MakeChainAndLoops() {
  PoseGraph2D graph = testing::MakeSquareLoopGraph(6, 3, 7);
  const size_t num_true = graph.edges.size();
  testing::AddFalseLoopClosures(0.5, 9, &graph);
  ChainAndLoops out;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const PoseGraphEdge& edge = graph.edges[e];
    if (!edge.loop_closure) {
      out.chain.edges.push_back(edge);
    } else {
      (e < num_true ? out.true_loops : out.false_loops).push_back(edge);
    }
  }
  OptimizePoseGraph(PoseGraphOptions(), &out.chain);
  return out;
}

TEST(LoopClosureConsistency, SeparatesTrueFromFalseLoopClosures) {
  const ChainAndLoops data = MakeChainAndLoops();
  ASSERT_FALSE(data.true_loops.empty());
  ASSERT_FALSE(data.false_loops.empty());
  const LoopClosureConsistency consistency(data.chain);
  const double c2 = ChiSquaredQuantile(0.99, 3);
  int true_inside = 0, false_outside = 0;
  for (const auto& edge : data.true_loops) {
    true_inside += consistency.MahalanobisLowerBound(edge) <= c2 ? 1 : 0;
  }
  for (const auto& edge : data.false_loops) {
    false_outside += consistency.MahalanobisLowerBound(edge) > c2 ? 1 : 0;
  }
  EXPECT_GE(true_inside, 0.9 * data.true_loops.size());
  EXPECT_GE(false_outside, 0.9 * data.false_loops.size());
}

// The path's covariance only adds to the edge's: d2 never exceeds the
// leave-out chi2, and a less certain solution lowers it.
TEST(LoopClosureConsistency, IsBelowTheLeaveOutChi2AndFallsWithUncertainty) {
  const ChainAndLoops data = MakeChainAndLoops();
  PoseGraph2D uncertain = data.chain;
  for (auto& edge : uncertain.edges) edge.information /= 4;
  const LoopClosureConsistency consistency(data.chain);
  const LoopClosureConsistency looser(uncertain);
  for (const auto& edge : data.true_loops) {
    const double d2 = consistency.MahalanobisLowerBound(edge);
    EXPECT_LE(d2, EdgeChi2(data.chain, edge) * (1 + 1e-9));
    EXPECT_LT(looser.MahalanobisLowerBound(edge), d2);
  }
}

TEST(LoopClosureConsistency, UnconnectedVerticesAreNotContradicted) {
  PoseGraph2D graph;
  graph.vertices[0] = SE2d::Identity();
  graph.vertices[1] = SE2d(1, 0, 0);
  graph.vertices[5] = SE2d(3, 3, 1);
  PoseGraphEdge edge;
  edge.from = 0;
  edge.to = 1;
  edge.measurement = SE2d(1, 0, 0);
  graph.edges.push_back(edge);
  const LoopClosureConsistency consistency(graph);
  PoseGraphEdge query;
  query.from = 1;
  query.to = 5;
  query.measurement = SE2d(-7, 2, 0.5);
  query.loop_closure = true;
  EXPECT_EQ(consistency.MahalanobisLowerBound(query), 0.0);
  query.to = 4;  // no pose
  EXPECT_THROW(consistency.MahalanobisLowerBound(query), std::invalid_argument);
}

}  // namespace
}  // namespace stripeslam
