#include "backend/posegraph/pose_graph_optimizer.h"

#include "backend/posegraph/loop_closure_consistency.h"
#include "backend/posegraph/pose_graph_residuals.h"
#include "backend/solver/solver_choice.h"

#include <Eigen/Eigenvalues>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace stripeslam {
namespace {

using Clock = std::chrono::steady_clock;

// How often the robust mode may bring one rejected loop closure back.
constexpr int kMaxReadmissions = 2;
// A loop closure whose leave-one-out residual covariance has a direction
// below this fraction of its largest is untestable there (and kept).
constexpr double kUntestable = 1e-6;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const SE2d& VertexOf(const PoseGraph2D& graph, int id) {
  const auto it = graph.vertices.find(id);
  if (it == graph.vertices.end()) {
    throw std::invalid_argument("pose graph: an edge names vertex " +
                                std::to_string(id) + ", which has no pose");
  }
  return it->second;
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(line);
  return lines;
}

bool IsConvergence(ceres::TerminationType type) {
  return type == ceres::CONVERGENCE;
}

// The Ceres problem of one graph, built once and reused across GNC
// iterations: each edge's loss is a wrapper whose weight can be reset.
class PoseGraphProblem {
 public:
  PoseGraphProblem(const PoseGraph2D& graph,
                   const std::map<int, SE2d>& initial,
                   PoseGraphObjective objective,
                   bool weighted)
      : graph_(graph), objective_(objective) {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.enable_fast_removal = true;
    problem_ = std::make_unique<ceres::Problem>(problem_options);
    for (const auto& [id, pose] : initial) {
      index_of_[id] = static_cast<int>(ids_.size());
      ids_.push_back(id);
      poses_.push_back({pose.x, pose.y, NormalizeAngle(pose.theta)});
    }
    losses_.resize(graph.edges.size());
    residual_ids_.resize(graph.edges.size(), nullptr);
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      if (weighted) {
        losses_[e] = std::make_unique<ceres::LossFunctionWrapper>(
            nullptr, ceres::DO_NOT_TAKE_OWNERSHIP);
      }
      AddEdge(e);
    }
    for (int id : GaugeAnchors(graph)) {
      if (problem_->HasParameterBlock(Block(id))) {
        problem_->SetParameterBlockConstant(Block(id));
      }
    }
  }

  // Scales edge e's cost by `weight` (1: plain least squares). Only for a
  // problem built `weighted`.
  void SetWeight(size_t e, double weight) {
    if (!losses_[e])
      throw std::logic_error("SetWeight on an unweighted problem");
    if (weight == 1.0) {
      losses_[e]->Reset(nullptr, ceres::TAKE_OWNERSHIP);
    } else {
      losses_[e]->Reset(
          new ceres::ScaledLoss(nullptr, weight, ceres::DO_NOT_TAKE_OWNERSHIP),
          ceres::TAKE_OWNERSHIP);
    }
  }

  // (Re-)adds edge e's residual to the problem.
  void AddEdge(size_t e) {
    if (residual_ids_[e] != nullptr) return;
    const PoseGraphEdge& edge = graph_.edges[e];
    ceres::CostFunction* cost = objective_ == PoseGraphObjective::kChi2
                                    ? RelativePoseChi2Residual::Create(
                                          edge.measurement, edge.information)
                                    : RelativePoseChordalResidual::Create(
                                          edge.measurement, edge.information);
    double* block_i = Block(edge.from);
    double* block_j = Block(edge.to);
    residual_ids_[e] =
        problem_->AddResidualBlock(cost, losses_[e].get(), block_i, block_j);
    for (double* block : {block_i, block_j}) {
      problem_->SetManifold(block, &manifold_);
    }
  }

  void RemoveEdge(size_t e) {
    if (residual_ids_[e] == nullptr) return;
    problem_->RemoveResidualBlock(residual_ids_[e]);
    residual_ids_[e] = nullptr;
  }
  bool HasEdge(size_t e) const { return residual_ids_[e] != nullptr; }

  ceres::Solver::Summary Solve(const ceres::Solver::Options& options) {
    ceres::Solver::Summary summary;
    ceres::Solve(options, problem_.get(), &summary);
    return summary;
  }

  // The poses as a graph (edges kept only if still in the problem).
  PoseGraph2D Current(bool kept_edges_only) const {
    PoseGraph2D out;
    for (size_t k = 0; k < ids_.size(); ++k) {
      out.vertices[ids_[k]] = SE2d(poses_[k][0], poses_[k][1], poses_[k][2]);
    }
    for (size_t e = 0; e < graph_.edges.size(); ++e) {
      if (!kept_edges_only || HasEdge(e)) out.edges.push_back(graph_.edges[e]);
    }
    return out;
  }

  // The Mahalanobis distance e^T (Sigma_edge + J Sigma J^T)^-1 e of each
  // listed edge at the current poses, Sigma the marginal covariance of its
  // two poses in the problem as it is (first order), J the Jacobian of the
  // relative pose. Entries stay `infinity` if the covariance fails.
  std::vector<double> MahalanobisDistances(const std::vector<size_t>& edges,
                                           bool edges_in_problem) {
    std::vector<double> distances(edges.size(),
                                  std::numeric_limits<double>::infinity());
    if (edges.empty()) return distances;
    std::set<std::pair<const double*, const double*>> pairs;
    const auto add_pair = [&](const double* a, const double* b) {
      pairs.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
    };
    for (size_t e : edges) {
      const double* a = Pose(graph_.edges[e].from);
      const double* b = Pose(graph_.edges[e].to);
      add_pair(a, a);
      add_pair(b, b);
      add_pair(a, b);
    }
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks(
        pairs.begin(), pairs.end());
    if (!covariance.Compute(blocks, problem_.get())) return distances;
    for (size_t k = 0; k < edges.size(); ++k) {
      const PoseGraphEdge& edge = graph_.edges[edges[k]];
      const double* a = Pose(edge.from);
      const double* b = Pose(edge.to);
      Eigen::Matrix<double, 6, 6> joint;
      Eigen::Matrix3d block;
      covariance.GetCovarianceBlock(a, a, block.data());
      joint.topLeftCorner<3, 3>() = block.transpose();
      covariance.GetCovarianceBlock(b, b, block.data());
      joint.bottomRightCorner<3, 3>() = block.transpose();
      covariance.GetCovarianceBlock(a, b, block.data());
      joint.topRightCorner<3, 3>() = block.transpose();  // row-major out
      joint.bottomLeftCorner<3, 3>() = block;
      // p = [R_a^T (t_b - t_a); theta_b - theta_a].
      const double c = std::cos(a[2]), s = std::sin(a[2]);
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      Eigen::Matrix<double, 3, 6> jacobian;
      jacobian << -c, -s, -s * dx + c * dy, c, s, 0,  //
          s, -c, -c * dx - s * dy, -s, c, 0,          //
          0, 0, -1, 0, 0, 1;
      const Eigen::Vector3d error = RelativePoseError(a, b, edge.measurement);
      // Left out: the prediction's covariance adds to the edge's; in the
      // problem: the residual's covariance is the edge's minus the fit's
      // (the leave-one-out statistic, Baarda's data snooping).
      const Eigen::Matrix3d fit = jacobian * joint * jacobian.transpose();
      const Eigen::Matrix3d total =
          edges_in_problem ? Eigen::Matrix3d(edge.information.inverse() - fit)
                           : Eigen::Matrix3d(edge.information.inverse() + fit);
      // A loop closure that nothing else constrains in some direction
      // (leverage 1: the residual covariance vanishes there) cannot be
      // tested; it stays. (Testing only the other directions rejected more
      // true loop closures on manhattan: 36 against 19.)
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(total);
      distances[k] =
          eigen.eigenvalues()(0) <= kUntestable * eigen.eigenvalues()(2)
              ? 0.0
              : error.dot(total.inverse() * error);
    }
    return distances;
  }

  double EdgeChi2At(size_t e) const {
    const PoseGraphEdge& edge = graph_.edges[e];
    const Eigen::Vector3d error =
        RelativePoseError(Pose(edge.from), Pose(edge.to), edge.measurement);
    return error.dot(edge.information * error);
  }

 private:
  double* Block(int id) { return poses_[index_of_.at(id)].data(); }
  const double* Pose(int id) const { return poses_[index_of_.at(id)].data(); }

  const PoseGraph2D& graph_;
  PoseGraphObjective objective_;
  std::vector<int> ids_;
  std::unordered_map<int, int> index_of_;
  std::vector<std::array<double, 3>> poses_;
  Pose2Manifold manifold_;
  std::vector<std::unique_ptr<ceres::LossFunctionWrapper>> losses_;
  std::vector<ceres::ResidualBlockId> residual_ids_;
  std::unique_ptr<ceres::Problem> problem_;  // destroyed before the above
};

ceres::Solver::Options MakeSolverOptions(const PoseGraphOptions& options) {
  ceres::Solver::Options solver = DefaultSolverOptions(options.num_threads);
  const auto type = ParseLinearSolverType(options.linear_solver);
  if (!type) {
    throw std::invalid_argument("unknown linear solver '" +
                                options.linear_solver +
                                "' (try sparse_normal_cholesky, dense_qr, "
                                "dense_normal_cholesky, cgnr)");
  }
  solver.linear_solver_type = *type;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.max_num_iterations = options.max_iterations;
  // Tight, so the solution really is the optimum.
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  return solver;
}

std::map<int, SE2d> Initialize(const PoseGraphOptions& options,
                               const PoseGraph2D& graph,
                               std::vector<double>* robust_weights) {
  const ChordalTranslationWeight translation_weight =
      options.objective == PoseGraphObjective::kChi2
          ? ChordalTranslationWeight::kInformation
          : ChordalTranslationWeight::kIsotropic;
  switch (options.init) {
    case PoseGraphInit::kFromFile: {
      std::map<int, SE2d> poses = OdometryInitialization(graph);
      for (const auto& [id, pose] : graph.vertices) poses[id] = pose;
      return poses;
    }
    case PoseGraphInit::kOdometry:
      return OdometryInitialization(graph);
    case PoseGraphInit::kChordal:
      if (options.robust) {
        RobustChordalOptions robust;
        robust.kernel = options.robust_kernel;
        robust.inlier_probability = options.inlier_probability;
        robust.mu_factor = options.gnc_mu_factor;
        robust.threshold_factor = options.init_threshold_factor;
        robust.translation_weight = translation_weight;
        return RobustChordalInitialization(graph, robust, robust_weights);
      }
      return ChordalInitialization(graph, translation_weight);
  }
  return {};
}

}  // namespace

double EdgeChi2(const PoseGraph2D& graph, const PoseGraphEdge& edge) {
  const SE2d& pose_i = VertexOf(graph, edge.from);
  const SE2d& pose_j = VertexOf(graph, edge.to);
  const double xi[3] = {pose_i.x, pose_i.y, pose_i.theta};
  const double xj[3] = {pose_j.x, pose_j.y, pose_j.theta};
  const Eigen::Vector3d error = RelativePoseError(xi, xj, edge.measurement);
  return error.dot(edge.information * error);
}

double Chi2Cost(const PoseGraph2D& graph) {
  double sum = 0;
  for (const PoseGraphEdge& edge : graph.edges) sum += EdgeChi2(graph, edge);
  return sum;
}

double ChordalCost(const PoseGraph2D& graph) {
  double sum = 0;
  for (const PoseGraphEdge& edge : graph.edges) {
    const SE2d& pose_i = VertexOf(graph, edge.from);
    const SE2d& pose_j = VertexOf(graph, edge.to);
    const double xi[3] = {pose_i.x, pose_i.y, pose_i.theta};
    const double xj[3] = {pose_j.x, pose_j.y, pose_j.theta};
    double residual[6];
    RelativePoseChordalResidual(edge.measurement, edge.information)(
        xi, xj, residual);
    for (double r : residual) sum += r * r;
  }
  return sum;
}

PoseGraphReport OptimizePoseGraph(const PoseGraphOptions& options,
                                  PoseGraph2D* graph) {
  if (graph == nullptr) throw std::invalid_argument("graph is null");
  for (double probability : {options.inlier_probability,
                             options.readmission_probability,
                             options.snooping_probability}) {
    if (!(probability > 0 && probability < 1)) {
      throw std::invalid_argument(
          "robust probabilities (inlier, readmission, snooping) must be in "
          "(0, 1)");
    }
  }
  const Clock::time_point start = Clock::now();
  const ceres::Solver::Options solver_options = MakeSolverOptions(options);
  for (int id : graph->fixed) {
    if (!graph->vertices.count(id)) {
      throw std::invalid_argument("FIX'd vertex " + std::to_string(id) +
                                  " has no pose to hold");
    }
  }

  PoseGraphReport report;
  report.objective = ToString(options.objective);
  report.init = ToString(options.init);
  report.linear_solver = options.linear_solver;
  report.num_vertices = static_cast<int>(graph->AllIds().size());
  report.num_edges = static_cast<int>(graph->edges.size());
  for (const auto& edge : graph->edges) {
    report.num_loop_closures += edge.loop_closure ? 1 : 0;
  }

  std::vector<double> weights;
  const std::map<int, SE2d> initial = Initialize(options, *graph, &weights);
  report.init_seconds = SecondsSince(start);
  {
    PoseGraph2D at_init = *graph;
    at_init.vertices = initial;
    report.initial_chi2 = Chi2Cost(at_init);
    report.initial_chordal = ChordalCost(at_init);
  }

  PoseGraphProblem problem(
      *graph, initial, options.objective, /*weighted=*/options.robust);
  const size_t num_edges = graph->edges.size();
  if (options.robust) {
    const double c2 = ChiSquaredQuantile(options.inlier_probability, 3);
    const bool warm = !weights.empty();
    if (!warm) weights.assign(num_edges, 1.0);
    double mu = 1.0;
    if (!warm) {
      double max_r2 = 0;
      for (size_t e = 0; e < num_edges; ++e) {
        if (graph->edges[e].loop_closure) {
          max_r2 = std::max(max_r2, problem.EdgeChi2At(e));
        }
      }
      mu = GncInitialMu(options.robust_kernel, max_r2, c2);
    }
    ceres::Solver::Options inner = solver_options;
    inner.max_num_iterations = options.gnc_inner_iterations;
    inner.function_tolerance = 1e-8;
    inner.parameter_tolerance = 1e-10;
    const auto solve = [&] {
      const ceres::Solver::Summary summary = problem.Solve(inner);
      report.iterations += static_cast<int>(summary.iterations.size()) - 1;
    };
    // GNC on the full problem only when the initialization did not classify
    // the loop closures (odometry or file init).
    for (int iteration = 0; !warm && iteration < options.max_gnc_iterations;
         ++iteration) {
      for (size_t e = 0; e < num_edges; ++e) {
        if (graph->edges[e].loop_closure) problem.SetWeight(e, weights[e]);
      }
      solve();
      ++report.gnc_iterations;
      bool binary = true, changed = false;
      for (size_t e = 0; e < num_edges; ++e) {
        if (!graph->edges[e].loop_closure) continue;
        const double w =
            GncWeight(options.robust_kernel, problem.EdgeChi2At(e), c2, mu);
        binary = binary && (w < 1e-6 || w > 1 - 1e-6);
        changed = changed || std::abs(w - weights[e]) > 1e-6;
        weights[e] = w;
      }
      if (GncReachedKernel(options.robust_kernel, mu) ||
          (options.robust_kernel == GncKernel::kTruncatedLeastSquares &&
           binary && !changed)) {
        break;
      }
      mu = GncNextMu(options.robust_kernel, mu, options.gnc_mu_factor);
    }
    // The inliers of the classification, solved plainly. Then rounds of
    // readmission and data snooping: a rejected loop closure comes back
    // when its error is consistent with the solution's uncertainty
    // (LoopClosureConsistency: a true loop closure that GNC dropped where
    // the graph is weakly held has a large leave-out chi2 but a small d2),
    // and the readmitted ones, with any loop closure whose chi2 in the solve
    // exceeds c2, are judged by their leave-one-out Mahalanobis distance at
    // the joint solution (which a false loop closure fitted into a floppy
    // graph does not pass).
    std::vector<bool> rejected(num_edges, false);
    std::vector<int> readmissions(num_edges, 0);
    const double bound_c2 =
        ChiSquaredQuantile(options.readmission_probability, 3);
    const double snoop_c2 = ChiSquaredQuantile(options.snooping_probability, 3);
    for (size_t e = 0; e < num_edges; ++e) {
      if (!graph->edges[e].loop_closure) continue;
      problem.SetWeight(e, 1.0);
      if (weights[e] < 0.5) {
        problem.RemoveEdge(e);
        rejected[e] = true;
      }
    }
    solve();
    for (int round = 0; round < options.max_consistency_rounds; ++round) {
      // Batch readmission by the path bound (jointly: loop closures that
      // GNC dropped together may only fit together).
      const PoseGraph2D solved = problem.Current(/*kept_edges_only=*/true);
      const LoopClosureConsistency consistency(solved);
      std::vector<size_t> suspects;
      for (size_t e = 0; e < num_edges; ++e) {
        if (!rejected[e] || readmissions[e] >= kMaxReadmissions) continue;
        if (consistency.MahalanobisLowerBound(graph->edges[e]) <= bound_c2) {
          problem.AddEdge(e);
          rejected[e] = false;
          ++readmissions[e];
          suspects.push_back(e);
        }
      }
      const bool readmitted = !suspects.empty();
      if (readmitted) solve();
      for (size_t e = 0; e < num_edges; ++e) {
        if (graph->edges[e].loop_closure && !rejected[e] &&
            readmissions[e] == 0) {
          suspects.push_back(e);
        }
      }
      // Data snooping on every loop closure in the solve (the GNC lets a
      // few false ones through on CSAIL): leave-one-out Mahalanobis
      // distance at the joint solution, at a loose quantile (at 0.99, 1 %
      // of true loop closures fail it, and dropping one costs more chi2
      // than it saves).
      const std::vector<double> distances =
          problem.MahalanobisDistances(suspects, /*edges_in_problem=*/true);
      bool removed = false;
      for (size_t k = 0; k < suspects.size(); ++k) {
        if (!(distances[k] <= snoop_c2)) {
          problem.RemoveEdge(suspects[k]);
          rejected[suspects[k]] = removed = true;
        }
      }
      if (removed) solve();
      ++report.consistency_rounds;
      if (!readmitted && !removed) break;
    }
    for (size_t e = 0; e < num_edges; ++e) {
      if (rejected[e]) {
        report.rejected_edge_indices.push_back(static_cast<int>(e));
      }
    }
    report.rejected_loop_closures =
        static_cast<int>(report.rejected_edge_indices.size());
  }

  ceres::Solver::Summary summary = problem.Solve(solver_options);
  report.iterations += static_cast<int>(summary.iterations.size()) - 1;
  report.full_report = SplitLines(summary.FullReport());
  // A Gauss-Newton-like polish: LM with a huge trust region from the
  // solution takes full Newton steps and confirms the optimum.
  ceres::Solver::Options polish = solver_options;
  polish.initial_trust_region_radius = 1e12;
  polish.max_trust_region_radius = 1e16;
  polish.max_num_iterations = 20;
  const ceres::Solver::Summary polished = problem.Solve(polish);
  report.iterations += static_cast<int>(polished.iterations.size()) - 1;
  report.termination = ceres::TerminationTypeToString(summary.termination_type);
  report.converged = IsConvergence(polished.termination_type);

  const PoseGraph2D kept = problem.Current(/*kept_edges_only=*/true);
  report.final_chi2 = Chi2Cost(kept);
  report.final_chordal = ChordalCost(kept);
  const PoseGraph2D all = problem.Current(/*kept_edges_only=*/false);
  report.final_chi2_all_edges = Chi2Cost(all);
  for (const auto& [id, pose] : all.vertices) graph->vertices[id] = pose;
  report.seconds = SecondsSince(start);
  return report;
}

nlohmann::json PoseGraphReport::ToJson() const {
  nlohmann::json json;
  json["objective"] = objective;
  json["init"] = init;
  json["linear_solver"] = linear_solver;
  json["vertices"] = num_vertices;
  json["edges"] = num_edges;
  json["loop_closures"] = num_loop_closures;
  json["initial_chi2"] = initial_chi2;
  json["final_chi2"] = final_chi2;
  json["initial_chordal"] = initial_chordal;
  json["final_chordal"] = final_chordal;
  json["final_chi2_all_edges"] = final_chi2_all_edges;
  json["iterations"] = iterations;
  json["gnc_iterations"] = gnc_iterations;
  json["termination"] = termination;
  json["converged"] = converged;
  json["seconds"] = seconds;
  json["init_seconds"] = init_seconds;
  json["consistency_rounds"] = consistency_rounds;
  json["rejected_loop_closures"] = rejected_loop_closures;
  json["rejected_edge_indices"] = rejected_edge_indices;
  json["ceres_full_report"] = full_report;
  return json;
}

std::string PoseGraphReport::ToText() const {
  std::string out;
  char line[256];
  const auto add = [&](const char* format, auto... values) {
    std::snprintf(line, sizeof(line), format, values...);
    out += line;
  };
  add("objective        %s (init %s, solver %s)\n",
      objective.c_str(),
      init.c_str(),
      linear_solver.c_str());
  add("graph            %d vertices, %d edges, %d loop closures\n",
      num_vertices,
      num_edges,
      num_loop_closures);
  add("chi2             %.10g -> %.10g\n", initial_chi2, final_chi2);
  add("chordal (SE-Sync f) %.10g -> %.10g\n", initial_chordal, final_chordal);
  if (rejected_loop_closures > 0 || gnc_iterations > 0) {
    add("robust           %d GNC iterations, %d loop closures rejected "
        "(chi2 over all edges %.10g)\n",
        gnc_iterations,
        rejected_loop_closures,
        final_chi2_all_edges);
  }
  add("iterations       %d, termination %s%s\n",
      iterations,
      termination.c_str(),
      converged ? "" : " (not converged)");
  add("time             %.3f s (initialization %.3f s)\n",
      seconds,
      init_seconds);
  return out;
}

std::optional<PoseGraphObjective> ParsePoseGraphObjective(
    const std::string& name) {
  if (name == "chi2") return PoseGraphObjective::kChi2;
  if (name == "chordal") return PoseGraphObjective::kChordal;
  return std::nullopt;
}

std::optional<PoseGraphInit> ParsePoseGraphInit(const std::string& name) {
  if (name == "file") return PoseGraphInit::kFromFile;
  if (name == "odometry") return PoseGraphInit::kOdometry;
  if (name == "chordal") return PoseGraphInit::kChordal;
  return std::nullopt;
}

std::string ToString(PoseGraphObjective objective) {
  return objective == PoseGraphObjective::kChi2 ? "chi2" : "chordal";
}

std::string ToString(PoseGraphInit init) {
  switch (init) {
    case PoseGraphInit::kFromFile:
      return "file";
    case PoseGraphInit::kOdometry:
      return "odometry";
    case PoseGraphInit::kChordal:
      return "chordal";
  }
  return "?";
}

}  // namespace stripeslam
