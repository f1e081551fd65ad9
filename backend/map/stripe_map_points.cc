#include "backend/map/stripe_map_points.h"

#include <cmath>

namespace stripeslam {

StripePointUse AddStripePoint(const Eigen::Vector3d& point_in_base,
                              const StripeMapPointOptions& options,
                              MapScan* scan) {
  if (!point_in_base.allFinite()) return StripePointUse::kIgnored;
  const double height = point_in_base.z();
  const Eigen::Vector2f xy = point_in_base.head<2>().cast<float>();
  if (height <= options.max_floor_height_meters) {
    scan->free_ends_in_base.push_back(xy);
    return StripePointUse::kFreeEnd;
  }
  if (height > options.min_obstacle_height_meters) {
    scan->hits_in_base.push_back(xy);
    return StripePointUse::kHit;
  }
  return StripePointUse::kIgnored;
}

}  // namespace stripeslam
