#include "backend/posegraph/pose_graph_optimizer.h"

#include "backend/posegraph/gnc_weights.h"
#include "backend/posegraph/pose_graph_initialization.h"
#include "backend/posegraph/pose_graph_residuals.h"
#include "backend/posegraph/pose_graph_summary.h"
#include "tests/backend/posegraph/synthetic_pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

namespace stripeslam {
namespace {

Eigen::Matrix3d NonDiagonalInformation() {
  Eigen::Matrix3d information;
  information << 40, 7, -3, 7, 25, 4, -3, 4, 90;
  return information;
}

TEST(RelativePoseChi2Residual, HalfSquaredNormTimesTwoIsChi2) {
  const Eigen::Matrix3d information = NonDiagonalInformation();
  const Eigen::Matrix3d s = UpperSqrtInformation(information);
  EXPECT_EQ(s(1, 0), 0.0);
  EXPECT_EQ(s(2, 0), 0.0);
  EXPECT_EQ(s(2, 1), 0.0);
  EXPECT_TRUE((s.transpose() * s).isApprox(information, 1e-12));

  const SE2d measurement(1.0, -0.4, 0.3);
  std::unique_ptr<ceres::CostFunction> cost(
      RelativePoseChi2Residual::Create(measurement, information));
  const double pose_i[3] = {0.5, 2.0, 3.0};
  const double pose_j[3] = {1.2, 2.9, -2.9};  // the angle error wraps
  const double* parameters[2] = {pose_i, pose_j};
  double residual[3] = {NAN, NAN, NAN};
  ASSERT_TRUE(cost->Evaluate(parameters, residual, nullptr));

  const SE2d i = SE2d::FromArray(pose_i), j = SE2d::FromArray(pose_j);
  const Eigen::Vector2d t_error =
      i.rotation().transpose() * (j.translation() - i.translation()) -
      measurement.translation();
  const Eigen::Vector3d e(
      t_error.x(),
      t_error.y(),
      NormalizeAngle(j.theta - i.theta - measurement.theta));
  EXPECT_LT(std::abs(e(2)), kPi);
  const Eigen::Map<const Eigen::Vector3d> r(residual);
  const double ceres_cost = 0.5 * r.squaredNorm();
  EXPECT_NEAR(2 * ceres_cost, e.dot(information * e), 1e-10);
  EXPECT_TRUE(r.isApprox(s * e, 1e-12));
}

TEST(RelativePoseChordalResidual, MatchesSeSyncEdgeCost) {
  const Eigen::Matrix3d information = NonDiagonalInformation();
  const SE2d measurement(1.0, -0.4, 0.3);
  const double pose_i[3] = {0.5, 2.0, 3.0};
  const double pose_j[3] = {1.2, 2.9, -2.9};
  double residual[6];
  RelativePoseChordalResidual(measurement, information)(
      pose_i, pose_j, residual);
  double f = 0;
  for (double r : residual) f += r * r;
  const double kappa = information(2, 2);
  const double tau = 2.0 / information.topLeftCorner<2, 2>().inverse().trace();
  const SE2d i = SE2d::FromArray(pose_i), j = SE2d::FromArray(pose_j);
  const double rotation_error = j.theta - i.theta - measurement.theta;
  const Eigen::Vector2d t = j.translation() - i.translation() -
                            i.rotation() * measurement.translation();
  EXPECT_NEAR(
      f,
      kappa * 4 * (1 - std::cos(rotation_error)) + tau * t.squaredNorm(),
      1e-10);
}

TEST(Pose2Manifold, WrapsTheAngle) {
  const Pose2Manifold manifold;
  const double x[3] = {1, 2, 3.0};
  const double delta[3] = {0.5, -0.5, 0.5};
  double y[3];
  ASSERT_TRUE(manifold.Plus(x, delta, y));
  EXPECT_DOUBLE_EQ(y[0], 1.5);
  EXPECT_NEAR(y[2], 3.5 - 2 * kPi, 1e-15);
  double back[3];
  ASSERT_TRUE(manifold.Minus(y, x, back));
  EXPECT_NEAR(back[2], 0.5, 1e-14);
}

TEST(ChiSquaredQuantile, MatchesTables) {
  EXPECT_NEAR(ChiSquaredQuantile(0.99, 3), 11.3449, 1e-4);
  EXPECT_NEAR(ChiSquaredQuantile(0.95, 3), 7.8147, 1e-4);
  EXPECT_NEAR(ChiSquaredQuantile(0.99, 1), 6.6349, 1e-4);
  EXPECT_NEAR(ChiSquaredQuantile(0.95, 2), 5.9915, 1e-4);
  EXPECT_THROW(ChiSquaredQuantile(1.0, 3), std::invalid_argument);
}

TEST(GncWeight, TruncatedLeastSquaresBecomesBinary) {
  const double c2 = 10;
  EXPECT_EQ(GncWeight(GncKernel::kTruncatedLeastSquares, 5, c2, 1e6), 1.0);
  EXPECT_EQ(GncWeight(GncKernel::kTruncatedLeastSquares, 15, c2, 1e6), 0.0);
  const double mu = GncInitialMu(GncKernel::kTruncatedLeastSquares, 1000, c2);
  EXPECT_GT(GncWeight(GncKernel::kTruncatedLeastSquares, 1000, c2, mu), 0.0);
  EXPECT_NEAR(GncWeight(GncKernel::kGemanMcClure, 0, c2, 1), 1.0, 1e-15);
  EXPECT_LT(GncWeight(GncKernel::kGemanMcClure, 100, c2, 1), 0.01);
}

TEST(ChordalInitialization, IsExactOnANoiseFreeGraph) {
  std::map<int, SE2d> truth;
  PoseGraph2D graph = testing::MakeSquareLoopGraph(5, 2, 1, &truth);
  for (auto& edge : graph.edges) {
    edge.measurement = truth.at(edge.from).between(truth.at(edge.to));
  }
  for (const auto& init :
       {ChordalInitialization(graph), OdometryInitialization(graph)}) {
    ASSERT_EQ(init.size(), truth.size());
    for (const auto& [id, pose] : truth) {
      EXPECT_NEAR(init.at(id).x, pose.x, 1e-9);
      EXPECT_NEAR(init.at(id).y, pose.y, 1e-9);
      EXPECT_NEAR(NormalizeAngle(init.at(id).theta - pose.theta), 0, 1e-9);
    }
  }
}

TEST(OdometryInitialization, ChainsNonConsecutiveIdsAndReversedEdges) {
  PoseGraph2D graph;
  const SE2d step(1.0, 0.0, 0.5);
  // 10 -> 20 forward, 30 -> 20 stored reversed, 40 from 30.
  graph.edges.push_back({10, 20, step, Eigen::Matrix3d::Identity(), true});
  graph.edges.push_back(
      {30, 20, step.inverse(), Eigen::Matrix3d::Identity(), true});
  graph.edges.push_back({30, 40, step, Eigen::Matrix3d::Identity(), true});
  const auto poses = OdometryInitialization(graph);
  const SE2d expected = step * step * step;
  EXPECT_NEAR(poses.at(40).x, expected.x, 1e-12);
  EXPECT_NEAR(poses.at(40).y, expected.y, 1e-12);
  EXPECT_NEAR(poses.at(40).theta, expected.theta, 1e-12);
  EXPECT_EQ(GaugeAnchors(graph), std::set<int>({10}));
}

TEST(OptimizePoseGraph, ReachesTheSameOptimumFromEveryInit) {
  const PoseGraph2D clean = testing::MakeSquareLoopGraph(6, 3, 7);
  std::vector<double> chi2;
  for (PoseGraphInit init :
       {PoseGraphInit::kChordal, PoseGraphInit::kOdometry}) {
    PoseGraph2D graph = clean;  // no vertex lines: the init makes them
    PoseGraphOptions options;
    options.init = init;
    const PoseGraphReport report = OptimizePoseGraph(options, &graph);
    EXPECT_TRUE(report.converged) << report.termination;
    EXPECT_EQ(graph.vertices.size(), 72u);
    EXPECT_NEAR(report.final_chi2, Chi2Cost(graph), 1e-9 * report.final_chi2);
    EXPECT_LE(report.final_chi2, report.initial_chi2);
    // The gauge: the first vertex stays at the identity.
    EXPECT_EQ(graph.vertices.at(0).x, 0.0);
    EXPECT_EQ(graph.vertices.at(0).theta, 0.0);
    chi2.push_back(report.final_chi2);
    // Starting again from the optimum finds nothing better.
    PoseGraphOptions again;
    again.init = PoseGraphInit::kFromFile;
    const PoseGraphReport rerun = OptimizePoseGraph(again, &graph);
    EXPECT_NEAR(rerun.final_chi2, report.final_chi2, 1e-9 * report.final_chi2);
  }
  EXPECT_NEAR(chi2[0], chi2[1], 1e-9 * chi2[0]);
  // Noise drawn from the information: chi2 ~ 3 (edges - vertices + 1).
  const double dof = 3.0 * (clean.edges.size() - 71);
  EXPECT_GT(chi2[0], 0.5 * dof);
  EXPECT_LT(chi2[0], 1.5 * dof);
}

TEST(OptimizePoseGraph, ChordalObjectiveIsMinimized) {
  PoseGraph2D graph = testing::MakeSquareLoopGraph(6, 2, 3);
  PoseGraphOptions options;
  options.objective = PoseGraphObjective::kChordal;
  const PoseGraphReport report = OptimizePoseGraph(options, &graph);
  EXPECT_NEAR(report.final_chordal, ChordalCost(graph), 1e-9);
  // Nudging any pose raises f.
  for (int id : {5, 20, 40}) {
    for (double step : {1e-4, -1e-4}) {
      PoseGraph2D nudged = graph;
      nudged.vertices[id].y += step;
      EXPECT_GT(ChordalCost(nudged), report.final_chordal);
    }
  }
  EXPECT_EQ(report.ToJson()["objective"], "chordal");
  EXPECT_FALSE(report.ToJson()["ceres_full_report"].empty());
  EXPECT_NE(report.ToText().find("chordal"), std::string::npos);
}

TEST(OptimizePoseGraph, HoldsFixedVerticesAndEveryComponent) {
  PoseGraph2D graph = testing::MakeSquareLoopGraph(4, 2, 5);
  // A second, disconnected copy with ids shifted by 100.
  const size_t num_edges = graph.edges.size();
  for (size_t e = 0; e < num_edges; ++e) {
    PoseGraphEdge copy = graph.edges[e];
    copy.from += 100;
    copy.to += 100;
    graph.edges.push_back(copy);
  }
  graph.vertices[3] = SE2d(5.0, 6.0, 0.7);
  graph.fixed.insert(3);
  EXPECT_EQ(GaugeAnchors(graph), std::set<int>({3, 100}));
  PoseGraphOptions options;
  const PoseGraphReport report = OptimizePoseGraph(options, &graph);
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(graph.vertices.at(3).x, 5.0);
  EXPECT_EQ(graph.vertices.at(3).theta, 0.7);
  EXPECT_EQ(graph.vertices.at(100).x, 0.0);
  // Both halves reach the same chi2: the gauge does not change the optimum.
  PoseGraph2D half = graph;
  half.edges.resize(num_edges);
  EXPECT_NEAR(
      Chi2Cost(half), 0.5 * report.final_chi2, 1e-6 * report.final_chi2);
}

TEST(OptimizePoseGraph, RejectsUnknownSolverNames) {
  PoseGraph2D graph = testing::MakeSquareLoopGraph(3, 1, 1);
  PoseGraphOptions options;
  options.linear_solver = "magic";
  EXPECT_THROW(OptimizePoseGraph(options, &graph), std::invalid_argument);
  options.linear_solver = "dense_qr";
  EXPECT_TRUE(OptimizePoseGraph(options, &graph).converged);
}

// Chi2 of the true edges (the first `num_true` of graph.edges).
double TrueEdgeChi2(const PoseGraph2D& graph, size_t num_true) {
  double sum = 0;
  for (size_t e = 0; e < num_true; ++e) sum += EdgeChi2(graph, graph.edges[e]);
  return sum;
}

TEST(OptimizePoseGraph, RobustModeSurvivesHalfFalseLoopClosures) {
  const PoseGraph2D clean = testing::MakeSquareLoopGraph(6, 4, 11);
  PoseGraph2D reference = clean;
  const double clean_chi2 =
      OptimizePoseGraph(PoseGraphOptions(), &reference).final_chi2;
  for (double fraction : {0.2, 0.5}) {
    SCOPED_TRACE(fraction);
    PoseGraph2D graph = clean;
    const int added = testing::AddFalseLoopClosures(fraction, 42, &graph);
    ASSERT_GT(added, 0);
    PoseGraphOptions options;
    options.robust = true;
    const PoseGraphReport report = OptimizePoseGraph(options, &graph);
    EXPECT_GE(report.rejected_loop_closures, added);
    int false_rejected = 0;
    for (int e : report.rejected_edge_indices) {
      false_rejected += e >= static_cast<int>(clean.edges.size()) ? 1 : 0;
    }
    EXPECT_EQ(false_rejected, added);
    EXPECT_NEAR(
        TrueEdgeChi2(graph, clean.edges.size()), clean_chi2, 0.01 * clean_chi2);
    // Without the robust mode the same graph is ruined.
    PoseGraph2D plain = clean;
    testing::AddFalseLoopClosures(fraction, 42, &plain);
    OptimizePoseGraph(PoseGraphOptions(), &plain);
    EXPECT_GT(TrueEdgeChi2(plain, clean.edges.size()), 2 * clean_chi2);
  }
}

TEST(InspectPoseGraphFile, ListsTheFacts) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "inspect_test.g2o").string();
  std::ofstream(path) << "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                         "EDGE_SE2 1 0 -1 0 0 1 0 0 1 0 1\nTAG x\n";
  std::map<std::string, std::string> facts;
  for (const auto& [name, value] : InspectPoseGraphFile(path)) {
    facts[name] = value;
  }
  EXPECT_EQ(facts["format"], "g2o");
  EXPECT_EQ(facts["vertices"], "2");
  EXPECT_EQ(facts["edges"], "2");
  EXPECT_EQ(facts["loop closures"], "0");
  EXPECT_EQ(facts["skipped lines"], "1");
  EXPECT_EQ(facts["has vertex lines"], "yes");
  EXPECT_EQ(facts["chi2 of the file's poses"], "0");
}

}  // namespace
}  // namespace stripeslam
