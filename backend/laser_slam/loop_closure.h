#pragma once

#include "backend/laser_slam/laser_slam_options.h"
#include "backend/scan_matching/likelihood_grid.h"
#include "backend/scan_matching/weighted_point.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace stripeslam {

struct LoopClosureCheck {
  bool accepted = false;
  SE2d submap_from_scan;
  double score = 0.0;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  std::string reason;  // why it was rejected
};

// Verifies a loop-closure candidate: branch-and-bound search of
// `scan` over a window of `search_radius_meters` (and the options' angular
// window) around `initial_submap_from_scan`, a score threshold, then the
// geometric consistency check: each of `neighbours` (earlier scans with
// their pose in the scan's frame, `scan_from_neighbour`) placed by the
// closure must match the submap on its own, nearby, with a good score.
LoopClosureCheck VerifyLoopClosure(
    const LikelihoodGrid& submap,
    const WeightedPoints2D& scan,
    const SE2d& initial_submap_from_scan,
    double search_radius_meters,
    const std::vector<WeightedPoints2D>& neighbours,
    const std::vector<SE2d>& scan_from_neighbour,
    const LaserSlamOptions& options);

}  // namespace stripeslam
