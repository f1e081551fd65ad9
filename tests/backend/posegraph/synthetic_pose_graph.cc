#include "tests/backend/posegraph/synthetic_pose_graph.h"

#include "backend/posegraph/pose_graph_residuals.h"
#include "frontend/geometry/angle.h"

#include <Eigen/LU>

#include <cmath>
#include <random>
#include <vector>

namespace stripeslam::testing {
namespace {

PoseGraphEdge NoisyEdge(int from,
                        int to,
                        const std::map<int, SE2d>& truth,
                        std::mt19937* random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  // A non-diagonal information: a random well-conditioned A^T A.
  Eigen::Matrix3d a;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a(r, c) = 0.3 * uniform(*random);
  }
  a += Eigen::Vector3d(8.0, 10.0, 30.0).asDiagonal().toDenseMatrix();
  PoseGraphEdge edge;
  edge.from = from;
  edge.to = to;
  edge.information = a.transpose() * a;
  // e = S^-1 z has covariance (S^T S)^-1 = information^-1.
  const Eigen::Vector3d z(normal(*random), normal(*random), normal(*random));
  const Eigen::Vector3d noise =
      UpperSqrtInformation(edge.information).inverse() * z;
  const SE2d between = truth.at(from).between(truth.at(to));
  edge.measurement = SE2d(between.x - noise(0),
                          between.y - noise(1),
                          NormalizeAngle(between.theta - noise(2)));
  edge.loop_closure = std::abs(from - to) != 1;
  return edge;
}

}  // namespace

PoseGraph2D MakeSquareLoopGraph(int side,
                                int laps,
                                uint32_t seed,
                                std::map<int, SE2d>* truth_out) {
  std::map<int, SE2d> truth;
  const int per_lap = 4 * side;
  const int num_poses = per_lap * laps;
  SE2d pose = SE2d::Identity();
  for (int k = 0; k < num_poses; ++k) {
    truth[k] = pose;
    const bool corner = (k + 1) % side == 0;
    // Laps drift outward a little so loop closures are not all identity.
    pose = pose * SE2d(1.0 + 0.01 * (k / per_lap), 0.0, corner ? kPi / 2 : 0.0);
  }
  std::mt19937 random(seed);
  PoseGraph2D graph;
  for (int k = 0; k + 1 < num_poses; ++k) {
    graph.edges.push_back(NoisyEdge(k, k + 1, truth, &random));
  }
  for (int k = per_lap; k < num_poses; ++k) {
    graph.edges.push_back(NoisyEdge(k - per_lap, k, truth, &random));
  }
  if (truth_out != nullptr) *truth_out = truth;
  return graph;
}

int AddFalseLoopClosures(double outlier_fraction,
                         uint32_t seed,
                         PoseGraph2D* graph) {
  std::vector<const PoseGraphEdge*> loop_closures;
  for (const auto& edge : graph->edges) {
    if (edge.loop_closure) loop_closures.push_back(&edge);
  }
  const std::vector<int> ids = graph->AllIds();
  const int count = static_cast<int>(std::lround(
      outlier_fraction / (1.0 - outlier_fraction) * loop_closures.size()));
  std::mt19937 random(seed);
  std::uniform_int_distribution<size_t> pick_id(0, ids.size() - 1);
  std::uniform_int_distribution<size_t> pick_edge(0, loop_closures.size() - 1);
  std::uniform_real_distribution<double> meters(-10.0, 10.0);
  std::uniform_real_distribution<double> radians(-kPi, kPi);
  std::vector<PoseGraphEdge> added;
  while (static_cast<int>(added.size()) < count) {
    const int i = ids[pick_id(random)], j = ids[pick_id(random)];
    if (std::abs(i - j) <= 1) continue;
    PoseGraphEdge edge;
    edge.from = i;
    edge.to = j;
    edge.measurement = SE2d(meters(random), meters(random), radians(random));
    edge.information = loop_closures[pick_edge(random)]->information;
    edge.loop_closure = true;
    added.push_back(edge);
  }
  graph->edges.insert(graph->edges.end(), added.begin(), added.end());
  return count;
}

}  // namespace stripeslam::testing
