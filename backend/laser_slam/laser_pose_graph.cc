#include "backend/laser_slam/laser_pose_graph.h"

#include "backend/posegraph/pose_graph_residuals.h"
#include "backend/solver/solver_choice.h"

#include <ceres/ceres.h>

namespace stripeslam {

LaserGraphSolve SolveLaserPoseGraph(const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<bool>& active,
                                    double loop_loss_scale,
                                    int max_iterations,
                                    int num_threads,
                                    std::vector<SE2d>* poses) {
  LaserGraphSolve solve;
  if (poses->size() < 2) return solve;
  std::vector<double> blocks(poses->size() * 3);
  for (size_t i = 0; i < poses->size(); ++i) {
    blocks[3 * i] = (*poses)[i].x;
    blocks[3 * i + 1] = (*poses)[i].y;
    blocks[3 * i + 2] = (*poses)[i].theta;
  }
  ceres::Problem problem;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (!active[e]) continue;
    const PoseGraphEdge& edge = edges[e];
    ceres::LossFunction* loss = edge.loop_closure && loop_loss_scale > 0
                                    ? new ceres::CauchyLoss(loop_loss_scale)
                                    : nullptr;
    problem.AddResidualBlock(
        RelativePoseChi2Residual::Create(edge.measurement, edge.information),
        loss,
        &blocks[3 * edge.from],
        &blocks[3 * edge.to]);
  }
  if (!problem.HasParameterBlock(&blocks[0])) return solve;
  problem.SetParameterBlockConstant(&blocks[0]);
  ceres::Solver::Options options = DefaultSolverOptions(num_threads);
  options.max_num_iterations = max_iterations;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  solve.initial_cost = summary.initial_cost;
  solve.final_cost = summary.final_cost;
  solve.iterations = static_cast<int>(summary.iterations.size());
  solve.termination = ceres::TerminationTypeToString(summary.termination_type);
  for (size_t i = 0; i < poses->size(); ++i) {
    (*poses)[i] = SE2d(
        blocks[3 * i], blocks[3 * i + 1], NormalizeAngle(blocks[3 * i + 2]));
  }
  return solve;
}

double EdgeChi2(const PoseGraphEdge& edge, const std::vector<SE2d>& poses) {
  const SE2d& a = poses[static_cast<size_t>(edge.from)];
  const SE2d& b = poses[static_cast<size_t>(edge.to)];
  const double pi[3] = {a.x, a.y, a.theta};
  const double pj[3] = {b.x, b.y, b.theta};
  const Eigen::Vector3d e = RelativePoseError(pi, pj, edge.measurement);
  return e.dot(edge.information * e);
}

}  // namespace stripeslam
