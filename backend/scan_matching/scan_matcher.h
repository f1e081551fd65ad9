#pragma once

#include "backend/scan_matching/ceres_scan_matcher.h"
#include "backend/scan_matching/correlative_scan_matcher.h"
#include "backend/scan_matching/likelihood_grid.h"
#include "backend/scan_matching/weighted_point.h"

#include <Eigen/Core>

namespace stripeslam {

struct ScanMatcherOptions {
  CorrelativeSearchOptions correlative;
  CeresScanMatcherOptions ceres;
  // A match whose refined score falls below this is reported as failed.
  double min_score = 0.35;
};

struct ScanMatchResult {
  bool success = false;
  SE2d map_from_scan;
  double correlative_score = 0.0;
  double score = 0.0;  // after refinement
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

// Matches weighted 2D points (a laser scan or a stripe submap) against a
// likelihood grid built from other points: branch-and-bound correlative
// search over the window around `initial_map_from_scan`, then Ceres
// refinement, with the information of the result.
ScanMatchResult MatchScan(const LikelihoodGrid& grid,
                          const WeightedPoints2D& points_in_scan,
                          const SE2d& initial_map_from_scan,
                          const ScanMatcherOptions& options);

}  // namespace stripeslam
