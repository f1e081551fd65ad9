#include "backend/posegraph/pose_graph_initialization.h"

#include "backend/posegraph/pose_graph_residuals.h"
#include "frontend/geometry/angle.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace stripeslam {
namespace {

// The graph's vertices numbered 0..n-1 in id order.
struct VertexIndex {
  std::vector<int> ids;
  std::unordered_map<int, int> index_of;

  explicit VertexIndex(const PoseGraph2D& graph) : ids(graph.AllIds()) {
    index_of.reserve(ids.size());
    for (size_t k = 0; k < ids.size(); ++k) {
      index_of[ids[k]] = static_cast<int>(k);
    }
  }
  int operator[](int id) const { return index_of.at(id); }
};

int FindRoot(std::vector<int>* parent, int k) {
  while ((*parent)[k] != k) {
    (*parent)[k] = (*parent)[(*parent)[k]];
    k = (*parent)[k];
  }
  return k;
}

SE2d AnchorPose(const PoseGraph2D& graph, int id) {
  const auto it = graph.vertices.find(id);
  return it == graph.vertices.end() ? SE2d::Identity() : it->second;
}

// One term (v_j - M v_i - d)^T W (v_j - M v_i - d) of a linear least
// squares over 2-vectors v per vertex (rotations as (cos, sin), or
// translations).
struct LinearTerm {
  int i = 0, j = 0;
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  Eigen::Matrix2d w = Eigen::Matrix2d::Identity();
};

// Solves the linear least squares with the vertices in `fixed` held at
// `values` (which also receives the solution), by sparse Cholesky of the
// normal equations.
void SolveLinear(const std::vector<LinearTerm>& terms,
                 const std::vector<bool>& fixed,
                 std::vector<Eigen::Vector2d>* values) {
  const int n = static_cast<int>(fixed.size());
  std::vector<int> free_index(n, -1);
  int num_free = 0;
  for (int k = 0; k < n; ++k) {
    if (!fixed[k]) free_index[k] = num_free++;
  }
  if (num_free == 0) return;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(terms.size() * 16 + 2 * num_free);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * num_free);
  const auto add_block = [&](int row, int col, const Eigen::Matrix2d& block) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        triplets.emplace_back(2 * row + r, 2 * col + c, block(r, c));
      }
    }
  };
  for (const LinearTerm& term : terms) {
    // residual = J_j v_j + J_i v_i + c with J_j = I, J_i = -M, c = -d.
    Eigen::Vector2d c = -term.d;
    const Eigen::Matrix2d j_i = -term.m;
    const int fi = free_index[term.i], fj = free_index[term.j];
    if (fi < 0) c += j_i * (*values)[term.i];
    if (fj < 0) c += (*values)[term.j];
    if (fi >= 0) {
      add_block(fi, fi, j_i.transpose() * term.w * j_i);
      rhs.segment<2>(2 * fi) -= j_i.transpose() * term.w * c;
    }
    if (fj >= 0) {
      add_block(fj, fj, term.w);
      rhs.segment<2>(2 * fj) -= term.w * c;
    }
    if (fi >= 0 && fj >= 0) {
      add_block(fi, fj, j_i.transpose() * term.w);
      add_block(fj, fi, term.w * j_i);
    }
  }
  // A tiny ridge keeps vertices cut off by zero weights solvable.
  for (int k = 0; k < 2 * num_free; ++k) triplets.emplace_back(k, k, 1e-12);
  Eigen::SparseMatrix<double> h(2 * num_free, 2 * num_free);
  h.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("chordal initialization: singular system");
  }
  const Eigen::VectorXd solution = solver.solve(rhs);
  for (int k = 0; k < n; ++k) {
    if (free_index[k] >= 0) {
      (*values)[k] = solution.segment<2>(2 * free_index[k]);
    }
  }
}

// Everything the two linear steps share.
struct ChordalProblem {
  const PoseGraph2D& graph;
  VertexIndex index;
  std::vector<bool> fixed;
  std::vector<SE2d> anchor_pose;

  explicit ChordalProblem(const PoseGraph2D& g)
      : graph(g), index(g), fixed(index.ids.size(), false) {
    anchor_pose.resize(index.ids.size());
    for (int id : GaugeAnchors(g)) {
      fixed[index[id]] = true;
      anchor_pose[index[id]] = AnchorPose(g, id);
    }
  }

  double Weight(const std::vector<double>& weights, size_t e) const {
    return weights.empty() ? 1.0 : weights[e];
  }

  std::vector<double> SolveRotations(const std::vector<double>& weights) const {
    std::vector<LinearTerm> terms;
    terms.reserve(graph.edges.size());
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      const PoseGraphEdge& edge = graph.edges[e];
      const double w = Weight(weights, e);
      if (w <= 0) continue;
      LinearTerm term;
      term.i = index[edge.from];
      term.j = index[edge.to];
      term.m = edge.measurement.rotation();
      term.w = Eigen::Matrix2d::Identity() *
               (w * RelativePoseChordalResidual::Kappa(edge.information));
      terms.push_back(term);
    }
    std::vector<Eigen::Vector2d> cos_sin(index.ids.size(),
                                         Eigen::Vector2d::Zero());
    for (size_t k = 0; k < cos_sin.size(); ++k) {
      if (fixed[k]) {
        cos_sin[k] = Eigen::Vector2d(std::cos(anchor_pose[k].theta),
                                     std::sin(anchor_pose[k].theta));
      }
    }
    SolveLinear(terms, fixed, &cos_sin);
    std::vector<double> theta(cos_sin.size());
    for (size_t k = 0; k < cos_sin.size(); ++k) {
      theta[k] = fixed[k] ? anchor_pose[k].theta
                          : std::atan2(cos_sin[k].y(), cos_sin[k].x());
    }
    return theta;
  }

  std::map<int, SE2d> SolveTranslations(
      const std::vector<double>& theta,
      ChordalTranslationWeight translation_weight,
      const std::vector<double>& weights) const {
    std::vector<LinearTerm> terms;
    terms.reserve(graph.edges.size());
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      const PoseGraphEdge& edge = graph.edges[e];
      const double w = Weight(weights, e);
      if (w <= 0) continue;
      LinearTerm term;
      term.i = index[edge.from];
      term.j = index[edge.to];
      const Eigen::Matrix2d rotation_i = SE2d(0, 0, theta[term.i]).rotation();
      term.d = rotation_i * edge.measurement.translation();
      term.w = translation_weight == ChordalTranslationWeight::kInformation
                   ? Eigen::Matrix2d(rotation_i *
                                     edge.information.topLeftCorner<2, 2>() *
                                     rotation_i.transpose())
                   : Eigen::Matrix2d(
                         Eigen::Matrix2d::Identity() *
                         RelativePoseChordalResidual::Tau(edge.information));
      term.w *= w;
      terms.push_back(term);
    }
    std::vector<Eigen::Vector2d> translation(index.ids.size(),
                                             Eigen::Vector2d::Zero());
    for (size_t k = 0; k < translation.size(); ++k) {
      if (fixed[k]) translation[k] = anchor_pose[k].translation();
    }
    SolveLinear(terms, fixed, &translation);
    std::map<int, SE2d> poses;
    for (size_t k = 0; k < translation.size(); ++k) {
      poses[index.ids[k]] = SE2d(
          translation[k].x(), translation[k].y(), NormalizeAngle(theta[k]));
    }
    return poses;
  }
};

}  // namespace

std::set<int> GaugeAnchors(const PoseGraph2D& graph) {
  const VertexIndex index(graph);
  const int n = static_cast<int>(index.ids.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const PoseGraphEdge& edge : graph.edges) {
    const int a = FindRoot(&parent, index[edge.from]);
    const int b = FindRoot(&parent, index[edge.to]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::set<int> anchors(graph.fixed.begin(), graph.fixed.end());
  std::vector<bool> component_anchored(n, false);
  for (int id : graph.fixed) {
    if (index.index_of.count(id)) {
      component_anchored[FindRoot(&parent, index[id])] = true;
    }
  }
  // Ids are sorted, so the first vertex met in a component is its smallest.
  for (int k = 0; k < n; ++k) {
    const int root = FindRoot(&parent, k);
    if (!component_anchored[root]) {
      component_anchored[root] = true;
      anchors.insert(index.ids[k]);
    }
  }
  return anchors;
}

std::map<int, SE2d> OdometryInitialization(const PoseGraph2D& graph) {
  const VertexIndex index(graph);
  const int n = static_cast<int>(index.ids.size());
  std::vector<std::vector<int>> incident(n);
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    incident[index[graph.edges[e].from]].push_back(static_cast<int>(e));
    incident[index[graph.edges[e].to]].push_back(static_cast<int>(e));
  }
  constexpr int kUnreached = std::numeric_limits<int>::max();
  std::vector<int> distance(n, kUnreached), parent_edge(n, -1);
  std::vector<bool> done(n, false);
  std::vector<SE2d> pose(n);
  std::deque<int> queue;
  for (int id : GaugeAnchors(graph)) {
    const int k = index[id];
    distance[k] = 0;
    pose[k] = AnchorPose(graph, id);
    queue.push_back(k);
  }
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    if (done[k]) continue;
    done[k] = true;
    if (parent_edge[k] >= 0) {
      const PoseGraphEdge& edge = graph.edges[parent_edge[k]];
      pose[k] = index[edge.to] == k
                    ? pose[index[edge.from]] * edge.measurement
                    : pose[index[edge.to]] * edge.measurement.inverse();
    }
    for (int e : incident[k]) {
      const PoseGraphEdge& edge = graph.edges[e];
      const int other =
          index[edge.from] == k ? index[edge.to] : index[edge.from];
      const int cost = edge.loop_closure ? 1 : 0;
      if (done[other] || distance[k] + cost >= distance[other]) continue;
      distance[other] = distance[k] + cost;
      parent_edge[other] = e;
      cost == 0 ? queue.push_front(other) : queue.push_back(other);
    }
  }
  std::map<int, SE2d> poses;
  for (int k = 0; k < n; ++k) poses[index.ids[k]] = pose[k];
  return poses;
}

std::map<int, SE2d> ChordalInitialization(const PoseGraph2D& graph) {
  return ChordalInitialization(graph, ChordalTranslationWeight::kInformation);
}

std::map<int, SE2d> ChordalInitialization(
    const PoseGraph2D& graph,
    ChordalTranslationWeight translation_weight,
    const std::vector<double>& edge_weights) {
  if (!edge_weights.empty() && edge_weights.size() != graph.edges.size()) {
    throw std::invalid_argument("ChordalInitialization: one weight per edge");
  }
  const ChordalProblem problem(graph);
  const std::vector<double> theta = problem.SolveRotations(edge_weights);
  return problem.SolveTranslations(theta, translation_weight, edge_weights);
}

std::map<int, SE2d> RobustChordalInitialization(
    const PoseGraph2D& graph,
    const RobustChordalOptions& options,
    std::vector<double>* edge_weights) {
  const ChordalProblem problem(graph);
  const size_t m = graph.edges.size();
  // The marginal information of each edge's rotation: 1 / cov(theta).
  std::vector<double> kappa(m);
  for (size_t e = 0; e < m; ++e) {
    kappa[e] = 1.0 / graph.edges[e].information.inverse()(2, 2);
  }
  const double c2 = options.threshold_factor *
                    ChiSquaredQuantile(options.inlier_probability, 1);
  std::vector<double> weights(m, 1.0);
  // GNC starts from the odometry chain's rotations, which no loop closure
  // (true or false) has touched, rather than from the corrupted least
  // squares over every edge.
  const std::map<int, SE2d> odometry = OdometryInitialization(graph);
  std::vector<double> theta(problem.index.ids.size());
  for (size_t k = 0; k < theta.size(); ++k) {
    theta[k] = odometry.at(problem.index.ids[k]).theta;
  }
  std::vector<double> r2(m, 0.0);
  const auto update_residuals = [&] {
    double max_r2 = 0;
    for (size_t e = 0; e < m; ++e) {
      const PoseGraphEdge& edge = graph.edges[e];
      const double error = NormalizeAngle(theta[problem.index[edge.to]] -
                                          theta[problem.index[edge.from]] -
                                          edge.measurement.theta);
      r2[e] = kappa[e] * error * error;
      if (edge.loop_closure) max_r2 = std::max(max_r2, r2[e]);
    }
    return max_r2;
  };
  double mu = GncInitialMu(options.kernel, update_residuals(), c2);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool binary = true;
    for (size_t e = 0; e < m; ++e) {
      if (!graph.edges[e].loop_closure) continue;
      weights[e] = GncWeight(options.kernel, r2[e], c2, mu);
      binary = binary && (weights[e] < 1e-6 || weights[e] > 1 - 1e-6);
    }
    theta = problem.SolveRotations(weights);
    update_residuals();
    if (GncReachedKernel(options.kernel, mu) ||
        (binary && options.kernel == GncKernel::kTruncatedLeastSquares &&
         iteration > 0)) {
      break;
    }
    mu = GncNextMu(options.kernel, mu, options.mu_factor);
  }
  // The final classification against the kernel itself.
  for (size_t e = 0; e < m; ++e) {
    if (graph.edges[e].loop_closure) weights[e] = r2[e] <= c2 ? 1.0 : 0.0;
  }
  theta = problem.SolveRotations(weights);

  // GNC again on the translation step with these rotations: a false loop
  // closure whose rotation happens to agree still has a wrong translation.
  const double c2_translation =
      options.threshold_factor *
      ChiSquaredQuantile(options.inlier_probability, 2);
  std::map<int, SE2d> poses =
      problem.SolveTranslations(theta, options.translation_weight, weights);
  const auto translation_r2 = [&](size_t e) {
    const PoseGraphEdge& edge = graph.edges[e];
    const SE2d& pose_i = poses.at(edge.from);
    const SE2d& pose_j = poses.at(edge.to);
    const Eigen::Vector2d error =
        pose_i.rotation().transpose() *
            (pose_j.translation() - pose_i.translation()) -
        edge.measurement.translation();
    return error.dot(edge.information.topLeftCorner<2, 2>() * error);
  };
  std::vector<bool> candidate(m);
  double max_translation_r2 = 0;
  for (size_t e = 0; e < m; ++e) {
    candidate[e] = graph.edges[e].loop_closure && weights[e] > 0;
    if (candidate[e]) {
      max_translation_r2 = std::max(max_translation_r2, translation_r2(e));
    }
  }
  mu = GncInitialMu(options.kernel, max_translation_r2, c2_translation);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool binary = true;
    for (size_t e = 0; e < m; ++e) {
      if (!candidate[e]) continue;
      weights[e] =
          GncWeight(options.kernel, translation_r2(e), c2_translation, mu);
      binary = binary && (weights[e] < 1e-6 || weights[e] > 1 - 1e-6);
    }
    poses =
        problem.SolveTranslations(theta, options.translation_weight, weights);
    if (GncReachedKernel(options.kernel, mu) ||
        (binary && options.kernel == GncKernel::kTruncatedLeastSquares &&
         iteration > 0)) {
      break;
    }
    mu = GncNextMu(options.kernel, mu, options.mu_factor);
  }
  for (size_t e = 0; e < m; ++e) {
    if (candidate[e]) {
      weights[e] = translation_r2(e) <= c2_translation ? 1.0 : 0.0;
    }
  }
  if (edge_weights != nullptr) *edge_weights = weights;
  return problem.SolveTranslations(theta, options.translation_weight, weights);
}

}  // namespace stripeslam
