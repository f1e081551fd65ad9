#include "backend/laser_slam/loop_closure.h"

#include "backend/scan_matching/scan_matcher.h"

#include <cmath>

namespace stripeslam {

LoopClosureCheck VerifyLoopClosure(
    const LikelihoodGrid& submap,
    const WeightedPoints2D& scan,
    const SE2d& initial_submap_from_scan,
    double search_radius_meters,
    const std::vector<WeightedPoints2D>& neighbours,
    const std::vector<SE2d>& scan_from_neighbour,
    const LaserSlamOptions& options) {
  LoopClosureCheck check;
  ScanMatcherOptions wide = options.sequential;
  wide.correlative.linear_window_meters = search_radius_meters;
  wide.correlative.angular_window_radians = options.loop_angular_window_radians;
  wide.correlative.min_score = options.loop_min_score;
  // The window is the drift's uncertainty: no preference inside it.
  wide.correlative.translation_penalty_per_m2 = 0;
  wide.correlative.rotation_penalty_per_rad2 = 0;
  wide.min_score = options.loop_min_score;
  const ScanMatchResult match =
      MatchScan(submap, scan, initial_submap_from_scan, wide);
  check.score = match.score;
  check.submap_from_scan = match.map_from_scan;
  if (!match.success) {
    check.reason = "score below loop_min_score";
    return check;
  }
  // Each neighbour, placed by the closure, must find itself there too.
  ScanMatcherOptions narrow = options.sequential;
  narrow.correlative.linear_window_meters = 2 * options.loop_consistency_meters;
  narrow.correlative.angular_window_radians =
      2 * options.loop_consistency_radians;
  narrow.min_score = options.loop_min_score;
  for (size_t i = 0; i < neighbours.size(); ++i) {
    const SE2d predicted = match.map_from_scan * scan_from_neighbour[i];
    const ScanMatchResult own =
        MatchScan(submap, neighbours[i], predicted, narrow);
    const SE2d offset = predicted.between(own.map_from_scan);
    if (!own.success ||
        std::hypot(offset.x, offset.y) > options.loop_consistency_meters ||
        std::abs(offset.theta) > options.loop_consistency_radians) {
      check.reason = "geometric consistency check failed";
      return check;
    }
  }
  check.accepted = true;
  check.information = match.information * options.loop_information_scale;
  return check;
}

}  // namespace stripeslam
