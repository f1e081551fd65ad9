#pragma once

#include "frontend/io/pose_graph_file.h"

#include <Eigen/Core>

#include <unordered_map>
#include <vector>

namespace stripeslam {

// Tests a loop closure left out of a pose-graph solution against that
// solution, with the uncertainty of the solution counted. The leave-out
// chi2 e^T information e overstates how wrong a true loop closure is where
// the graph is weakly held (a long chain closed by few edges): the relative
// pose of its two vertices is then uncertain, and a solve with the edge
// moves them at little cost. The test statistic is
//   d2 = e^T (Sigma_edge + Sigma_path)^-1 e,
// e the edge's error at the solution and Sigma_path the covariance of the
// relative pose composed along one path of the solved graph (first order,
// at the solution). Any path's covariance bounds the relative pose's
// marginal covariance in the whole graph from above, so d2 is a lower bound
// on the edge's linearized Mahalanobis distance: an edge with a large d2 is
// certainly inconsistent, one with a small d2 may come back for a solve.
// The path is the one of least summed trace(Sigma_edge) (Dijkstra).
class LoopClosureConsistency {
 public:
  // `solution` holds the poses and the edges that were in the solve.
  explicit LoopClosureConsistency(const PoseGraph2D& solution);

  // d2 of `edge` (whose vertices must be in the solution); 0 when they are
  // not connected in the solved graph (nothing contradicts the edge).
  double MahalanobisLowerBound(const PoseGraphEdge& edge) const;

 private:
  struct Arc {
    int edge = 0;   // index into solution_.edges
    int other = 0;  // the vertex at the far end (index)
  };
  const PoseGraph2D& solution_;
  std::vector<int> ids_;
  std::unordered_map<int, int> index_of_;
  std::vector<std::vector<Arc>> arcs_;
  std::vector<Eigen::Matrix3d> covariance_;  // of each edge's measurement
  std::vector<double> length_;               // trace of covariance_
  // Dijkstra scratch, reset after each query.
  mutable std::vector<double> distance_;
  mutable std::vector<int> parent_arc_edge_, parent_vertex_;
};

}  // namespace stripeslam
