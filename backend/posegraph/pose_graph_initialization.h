#pragma once

#include "backend/posegraph/gnc_weights.h"
#include "frontend/geometry/se2.h"
#include "frontend/io/pose_graph_file.h"

#include <map>
#include <set>
#include <vector>

namespace stripeslam {

// The vertices held constant for the gauge: every FIX'd vertex, and in each
// connected component without one, its smallest id. An anchor keeps its
// pose from graph.vertices (identity if the file has none).
std::set<int> GaugeAnchors(const PoseGraph2D& graph);

// Chains edge measurements outward from the anchors along a spanning tree
// that uses as few loop closures as possible (0-1 BFS: sequential edges
// cost 0, loop closures 1), so ids need not be consecutive.
std::map<int, SE2d> OdometryInitialization(const PoseGraph2D& graph);

// How ChordalInitialization weighs the translation step.
enum class ChordalTranslationWeight {
  kInformation,  // R_i info_xy R_i^T: the chi2's translation block
  kIsotropic,    // tau I, tau = 2 / trace(inv(info_xy)): SE-Sync's f
};

// Rotation-first initialization (Carlone et al., ICRA 2015): the chordal
// relaxation min sum kappa ||R_j - R_i R_ij||_F^2 over unconstrained
// (cos, sin) per vertex, a sparse linear least squares, projected to SO(2);
// then the linear least squares for translations with rotations fixed.
// `edge_weights` (empty: all 1) scales each edge in both steps.
std::map<int, SE2d> ChordalInitialization(const PoseGraph2D& graph);
std::map<int, SE2d> ChordalInitialization(
    const PoseGraph2D& graph,
    ChordalTranslationWeight translation_weight,
    const std::vector<double>& edge_weights = {});

// ChordalInitialization that survives false loop closures: GNC on the
// rotation step (loop closures weighted, sequential edges trusted), with
// residual kappa_marginal * wrap(theta_j - theta_i - theta_ij)^2 against the
// chi2(1) quantile `inlier_probability`; then the translation step with the
// final weights. Returns the weight of every edge in `edge_weights`.
struct RobustChordalOptions {
  GncKernel kernel = GncKernel::kTruncatedLeastSquares;
  double inlier_probability = 0.99;
  // Multiplies both thresholds (rotation chi2(1), translation chi2(2)).
  // The steps are relaxations (rotations without the translations'
  // information, then translations with rotations fixed), so a true loop
  // closure's residual there can exceed its quantile several times where
  // the odometry drifts; the later full solve judges at the quantile itself.
  double threshold_factor = 1.0;
  double mu_factor = 1.4;
  int max_iterations = 100;
  ChordalTranslationWeight translation_weight =
      ChordalTranslationWeight::kInformation;
};
std::map<int, SE2d> RobustChordalInitialization(
    const PoseGraph2D& graph,
    const RobustChordalOptions& options,
    std::vector<double>* edge_weights);

}  // namespace stripeslam
