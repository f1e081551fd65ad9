#pragma once

#include "backend/posegraph/gnc_weights.h"
#include "backend/posegraph/pose_graph_initialization.h"
#include "frontend/geometry/se2.h"
#include "frontend/io/pose_graph_file.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

enum class PoseGraphObjective {
  kChi2,     // sum over edges of e^T information e
  kChordal,  // SE-Sync's f (pose_graph_residuals.h)
};

enum class PoseGraphInit {
  kFromFile,  // graph->vertices; missing vertices chained by odometry
  kOdometry,  // OdometryInitialization
  kChordal,   // ChordalInitialization (robust: RobustChordalInitialization)
};

struct PoseGraphOptions {
  PoseGraphObjective objective = PoseGraphObjective::kChi2;
  PoseGraphInit init = PoseGraphInit::kChordal;
  // Treat every loop closure (|i - j| != 1) as a possible outlier: GNC
  // (rotation step in the chordal initialization, then the full problem),
  // rejection of loop closures whose chi2 exceeds the threshold, and a
  // final plain solve on the inliers. Sequential edges stay Gaussian.
  bool robust = false;
  std::string linear_solver = "sparse_normal_cholesky";
  int max_iterations = 200;  // per Levenberg-Marquardt solve
  int num_threads = 1;

  // Robust mode. An edge is an inlier when its chi2 e^T information e is
  // below the chi2(3) quantile at `inlier_probability` (11.34 at 0.99).
  GncKernel robust_kernel = GncKernel::kTruncatedLeastSquares;
  double inlier_probability = 0.99;
  // After the GNC, rounds of readmission and data snooping: a rejected loop
  // closure whose LoopClosureConsistency d2 is below the chi2(3) quantile
  // at readmission_probability comes back (in a batch), and stays if its
  // leave-one-out Mahalanobis distance at the joint solution is below the
  // quantile at snooping_probability. Both are looser than the inlier
  // quantile: the two tests are first order at a solution that lacks the
  // edges, and a true loop closure lost costs more than the tail it cuts.
  // Chosen on the intel and manhattan runs of pose_graph_dataset_test: the
  // snooping quantile works from ~30 to ~40 (25.9 loses a true manhattan
  // loop closure, 45 keeps false intel ones), a narrow window.
  double readmission_probability = 0.9999;  // 21.1
  double snooping_probability = 0.9999997;  // 33.0
  int max_consistency_rounds = 10;
  // RobustChordalOptions::threshold_factor of the robust initialization.
  double init_threshold_factor = 1.0;
  double gnc_mu_factor = 1.4;     // mu step of the GNC schedule
  int max_gnc_iterations = 40;    // outer GNC iterations on the full problem
  int gnc_inner_iterations = 30;  // LM iterations per GNC iteration
};

struct PoseGraphReport {
  std::string objective, init, linear_solver;
  int num_vertices = 0, num_edges = 0, num_loop_closures = 0;
  // Costs at the initialization and at the solution (chi2 = sum e^T info e;
  // chordal = SE-Sync's f), over the edges kept (robust: the inliers).
  double initial_chi2 = 0, final_chi2 = 0;
  double initial_chordal = 0, final_chordal = 0;
  double final_chi2_all_edges = 0;  // including rejected loop closures
  int iterations = 0;               // LM iterations over every solve
  int gnc_iterations = 0;           // robust mode
  int consistency_rounds = 0;       // robust mode
  std::string termination;          // of the last solve
  bool converged = false;  // the last solve ended by a convergence test
  double seconds = 0;      // wall time, initialization included
  double init_seconds = 0;
  int rejected_loop_closures = 0;
  std::vector<int> rejected_edge_indices;  // into graph->edges
  std::vector<std::string> full_report;  // Ceres FullReport() of the main solve

  nlohmann::json ToJson() const;
  std::string ToText() const;
};

// Optimizes graph->vertices in place (vertices missing from the file are
// created by the init). Throws std::invalid_argument for unknown solver
// names or bad options.
PoseGraphReport OptimizePoseGraph(const PoseGraphOptions& options,
                                  PoseGraph2D* graph);

// Sum over edges of e^T information e at graph.vertices (every edge's
// vertices must be present; throws std::invalid_argument otherwise).
double Chi2Cost(const PoseGraph2D& graph);
// SE-Sync's f = sum kappa ||R_j - R_i R_ij||_F^2 + tau ||t_j - t_i - R_i
// t_ij||^2.
double ChordalCost(const PoseGraph2D& graph);
// The chi2 e^T information e of one edge.
double EdgeChi2(const PoseGraph2D& graph, const PoseGraphEdge& edge);

// Parses "chi2"/"chordal" and "file"/"odometry"/"chordal".
std::optional<PoseGraphObjective> ParsePoseGraphObjective(
    const std::string& name);
std::optional<PoseGraphInit> ParsePoseGraphInit(const std::string& name);
std::string ToString(PoseGraphObjective objective);
std::string ToString(PoseGraphInit init);

}  // namespace stripeslam
