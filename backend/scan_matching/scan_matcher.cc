#include "backend/scan_matching/scan_matcher.h"

namespace stripeslam {

ScanMatchResult MatchScan(const LikelihoodGrid& grid,
                          const WeightedPoints2D& points_in_scan,
                          const SE2d& initial_map_from_scan,
                          const ScanMatcherOptions& options) {
  ScanMatchResult result;
  result.map_from_scan = initial_map_from_scan;
  const CorrelativeMatch coarse = CorrelativeMatchScan(
      grid, points_in_scan, initial_map_from_scan, options.correlative);
  if (!coarse.found) return result;
  result.correlative_score = coarse.score;
  const ScanRefinement fine = RefineScanMatch(
      grid, points_in_scan, coarse.map_from_scan, options.ceres);
  result.map_from_scan = fine.map_from_scan;
  result.score = fine.score;
  result.information = fine.information;
  result.success = fine.score >= options.min_score;
  return result;
}

}  // namespace stripeslam
