#pragma once

#include "backend/scan_matching/likelihood_grid.h"
#include "backend/scan_matching/weighted_point.h"
#include "frontend/geometry/se2.h"

namespace stripeslam {

struct CorrelativeSearchOptions {
  // Half-widths of the search window around the initial pose.
  double linear_window_meters = 0.3;
  double angular_window_radians = DegreesToRadians(20.0);
  // Rotation step; 0 picks the step that moves the farthest point by about
  // one cell (Olson 2009), never coarser than `max_angular_step_radians`.
  double angular_step_radians = 0.0;
  double max_angular_step_radians = DegreesToRadians(1.0);
  // Candidates scoring below this are not reported (and pruned early).
  double min_score = 0.0;
  // Depth of the branch-and-bound pyramid; 0 picks the depth that covers
  // the linear window with a handful of top-level candidates.
  int branch_and_bound_depth = 0;
  // A pose's score is multiplied by exp(-(kt |t - t0|^2 + kr (θ - θ0)^2)):
  // along a featureless wall many poses score alike, and the one nearest
  // the prediction should win, not a corner of the window (0: off).
  double translation_penalty_per_m2 = 0.0;
  double rotation_penalty_per_rad2 = 0.0;
};

struct CorrelativeMatch {
  bool found = false;
  SE2d map_from_scan;
  double score = 0.0;  // weighted mean likelihood of the points, in [0, 1]
};

// Exhaustive-equivalent search of the window by branch and bound over a
// max-pyramid of the grid (Olson 2009, Hess et al. 2016): for every
// rotation, translations at cell steps; returns the best-scoring pose, on
// the grid's lattice (refine it with RefineScanMatch).
CorrelativeMatch CorrelativeMatchScan(const LikelihoodGrid& grid,
                                      const WeightedPoints2D& points_in_scan,
                                      const SE2d& initial_map_from_scan,
                                      const CorrelativeSearchOptions& options);

// The weighted mean likelihood of the points at a pose (nearest cell).
double ScoreScan(const LikelihoodGrid& grid,
                 const WeightedPoints2D& points_in_scan,
                 const SE2d& map_from_scan);

}  // namespace stripeslam
