#pragma once

#include "frontend/geometry/se2.h"

#include <Eigen/Core>

#include <vector>

namespace stripeslam {

// A 2D point with a weight (its inverse variance, relative): the unit both
// the laser pipeline (weight 1 per beam) and the stripe pipeline (weight
// from the range model's covariance) hand to the scan matcher.
struct WeightedPoint2D {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

using WeightedPoints2D = std::vector<WeightedPoint2D>;

// Maps every point of `points_in_source` into `target`.
inline WeightedPoints2D TransformPoints(const SE2d& target_from_source,
                                        const WeightedPoints2D& points) {
  WeightedPoints2D out(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    out[i].point = target_from_source * points[i].point;
    out[i].weight = points[i].weight;
  }
  return out;
}

// Keeps one point per `cell_meters` square (the first seen, in order), so
// dense returns near the sensor do not outvote far walls. Deterministic.
WeightedPoints2D VoxelFilter(const WeightedPoints2D& points,
                             double cell_meters);

}  // namespace stripeslam
