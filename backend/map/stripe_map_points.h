#pragma once

#include "backend/output/smoothing_result.h"

#include <Eigen/Core>

namespace stripeslam {

// Which stripe points become walls in the occupancy grid. The stripe meets
// the floor at a grazing angle, so a floor point's height comes with an
// error that grows with range (a few centimetres at 1 m on simulated runs,
// above or below the floor), while the walls the stripe lights far away
// are lit low, near the floor. One height threshold drew many floor points
// as walls; two keep the ambiguous band out of the map.
struct StripeMapPointOptions {
  // At or below this height (negative heights included: nothing stands
  // below the floor) a point is on the floor: free space up to it.
  double max_floor_height_meters = 0.015;
  // Above this height a point is an obstacle hit. In between it could be
  // either and is left out of the map.
  double min_obstacle_height_meters = 0.03;
};

// How AddStripePoint classified a point.
enum class StripePointUse { kHit, kFreeEnd, kIgnored };

// Adds one stripe point (`point_in_base`: x, y on the floor plane, z the
// height above it) to `scan`: a hit, a free-only end, or nothing (above).
// Non-finite points are ignored. The 3D point is not added to
// `scan->points_in_base` (the caller keeps those for the PLY export).
StripePointUse AddStripePoint(const Eigen::Vector3d& point_in_base,
                              const StripeMapPointOptions& options,
                              MapScan* scan);

}  // namespace stripeslam
