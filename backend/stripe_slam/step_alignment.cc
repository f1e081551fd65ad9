#include "backend/stripe_slam/step_alignment.h"

#include "backend/scan_matching/correlative_scan_matcher.h"
#include "backend/scan_matching/likelihood_grid.h"

namespace stripeslam {

StepAlignment AlignStretchToPast(const WeightedPoints2D& past_in_world,
                                 const WeightedPoints2D& stretch_in_world,
                                 const SE2d& pivot,
                                 const StepAlignmentOptions& options) {
  StepAlignment result;
  const WeightedPoints2D past =
      VoxelFilter(past_in_world, options.voxel_meters);
  const WeightedPoints2D stretch = VoxelFilter(
      TransformPoints(pivot.inverse(), stretch_in_world), options.voxel_meters);
  if (static_cast<int>(past.size()) < options.min_points ||
      static_cast<int>(stretch.size()) < options.min_points) {
    return result;
  }
  LikelihoodGridOptions grid_options;
  grid_options.resolution_meters = options.resolution_meters;
  grid_options.sigma_meters = options.sigma_meters;
  grid_options.padding_meters =
      options.linear_window_meters + 4 * options.sigma_meters;
  const LikelihoodGrid grid(past, grid_options);
  CorrelativeSearchOptions search;
  search.linear_window_meters = options.linear_window_meters;
  search.angular_window_radians = options.angular_window_radians;
  search.angular_step_radians = options.angular_step_radians;
  const CorrelativeMatch match =
      CorrelativeMatchScan(grid, stretch, pivot, search);
  result.initial_score = ScoreScan(grid, stretch, pivot);
  result.score = match.score;
  if (!match.found ||
      match.score < result.initial_score + options.min_score_gain) {
    return result;
  }
  result.applied = true;
  result.correction = match.map_from_scan * pivot.inverse();
  return result;
}

}  // namespace stripeslam
