#pragma once

#include "frontend/geometry/se2.h"
#include "frontend/io/pose_graph_file.h"

#include <string>
#include <vector>

namespace stripeslam {

struct LaserGraphSolve {
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;
  std::string termination;
};

// Solves the keyframe pose graph in place: chi2 residuals (S e, S^T S =
// information) on every edge whose `active` flag is set, a Cauchy loss of
// `loop_loss_scale` on loop closures (odometry and sequential matches stay
// Gaussian), pose 0 fixed for the gauge. Warm-started from `poses`.
// A small graph of the laser pipeline's own: helper A's general optimizer
// (backend/posegraph) is not available to it yet.
LaserGraphSolve SolveLaserPoseGraph(const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<bool>& active,
                                    double loop_loss_scale,
                                    int max_iterations,
                                    int num_threads,
                                    std::vector<SE2d>* poses);

// chi2 = e^T Omega e of one edge at the given poses.
double EdgeChi2(const PoseGraphEdge& edge, const std::vector<SE2d>& poses);

}  // namespace stripeslam
