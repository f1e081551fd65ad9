#include "backend/posegraph/loop_closure_consistency.h"

#include "frontend/geometry/angle.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

namespace stripeslam {
namespace {

constexpr double kUnreached = std::numeric_limits<double>::infinity();

// (x, y, theta) of a_from_b = world_from_a^-1 world_from_b.
Eigen::Vector3d Relative(const SE2d& world_from_a, const SE2d& world_from_b) {
  const SE2d a_from_b = world_from_a.inverse() * world_from_b;
  return {a_from_b.x, a_from_b.y, a_from_b.theta};
}

}  // namespace

LoopClosureConsistency::LoopClosureConsistency(const PoseGraph2D& solution)
    : solution_(solution) {
  for (const auto& [id, pose] : solution.vertices) {
    index_of_[id] = static_cast<int>(ids_.size());
    ids_.push_back(id);
  }
  arcs_.resize(ids_.size());
  for (size_t e = 0; e < solution.edges.size(); ++e) {
    const PoseGraphEdge& edge = solution.edges[e];
    const int i = index_of_.at(edge.from), j = index_of_.at(edge.to);
    arcs_[i].push_back({static_cast<int>(e), j});
    arcs_[j].push_back({static_cast<int>(e), i});
    covariance_.push_back(edge.information.inverse());
    length_.push_back(covariance_.back().trace());
  }
  distance_.assign(ids_.size(), kUnreached);
  parent_arc_edge_.assign(ids_.size(), -1);
  parent_vertex_.assign(ids_.size(), -1);
}

double LoopClosureConsistency::MahalanobisLowerBound(
    const PoseGraphEdge& edge) const {
  const auto from_it = index_of_.find(edge.from);
  const auto to_it = index_of_.find(edge.to);
  if (from_it == index_of_.end() || to_it == index_of_.end()) {
    throw std::invalid_argument(
        "LoopClosureConsistency: an edge names a vertex with no pose");
  }
  const int source = from_it->second, target = to_it->second;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::vector<int> touched{source};
  distance_[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [distance, k] = queue.top();
    queue.pop();
    if (distance > distance_[k]) continue;
    if (k == target) break;
    for (const Arc& arc : arcs_[k]) {
      const double next = distance + length_[arc.edge];
      if (next < distance_[arc.other]) {
        if (distance_[arc.other] == kUnreached) touched.push_back(arc.other);
        distance_[arc.other] = next;
        parent_arc_edge_[arc.other] = arc.edge;
        parent_vertex_[arc.other] = k;
        queue.push({next, arc.other});
      }
    }
  }
  const bool reached = distance_[target] != kUnreached;
  std::vector<std::pair<int, int>> path;  // (edge, vertex it leads to)
  if (reached) {
    for (int k = target; k != source; k = parent_vertex_[k]) {
      path.push_back({parent_arc_edge_[k], k});
    }
    std::reverse(path.begin(), path.end());
  }
  for (int k : touched) {
    distance_[k] = kUnreached;
    parent_arc_edge_[k] = parent_vertex_[k] = -1;
  }
  if (!reached) return 0.0;

  // Compose source_from_k = source_from_prev * prev_from_k along the path;
  // first order: Sigma <- J_a Sigma J_a^T + J_b Sigma_step J_b^T.
  const auto pose = [&](int k) -> const SE2d& {
    return solution_.vertices.at(ids_[k]);
  };
  Eigen::Vector3d source_from_k = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int previous = source;
  for (const auto& [e, k] : path) {
    const PoseGraphEdge& step_edge = solution_.edges[e];
    Eigen::Matrix3d step_covariance = covariance_[e];
    if (index_of_.at(step_edge.from) != previous) {
      // Walked backwards: the step is the inverse of the edge's pose.
      const Eigen::Vector3d forward = Relative(pose(k), pose(previous));
      const double c = std::cos(forward(2)), s = std::sin(forward(2));
      Eigen::Matrix3d inverse_jacobian;
      inverse_jacobian << -c, -s, s * forward(0) - c * forward(1), s, -c,
          c * forward(0) + s * forward(1), 0, 0, -1;
      step_covariance =
          inverse_jacobian * step_covariance * inverse_jacobian.transpose();
    }
    const Eigen::Vector3d step = Relative(pose(previous), pose(k));
    const double c = std::cos(source_from_k(2)), s = std::sin(source_from_k(2));
    Eigen::Matrix3d jacobian_a;
    jacobian_a << 1, 0, -s * step(0) - c * step(1), 0, 1,
        c * step(0) - s * step(1), 0, 0, 1;
    Eigen::Matrix3d jacobian_b;
    jacobian_b << c, -s, 0, s, c, 0, 0, 0, 1;
    covariance = jacobian_a * covariance * jacobian_a.transpose() +
                 jacobian_b * step_covariance * jacobian_b.transpose();
    source_from_k = Relative(pose(source), pose(k));
    previous = k;
  }
  Eigen::Vector3d error =
      Relative(pose(source), pose(target)) -
      Eigen::Vector3d(
          edge.measurement.x, edge.measurement.y, edge.measurement.theta);
  error(2) = NormalizeAngle(error(2));
  const Eigen::Matrix3d total = covariance + edge.information.inverse();
  return error.dot(total.inverse() * error);
}

}  // namespace stripeslam
