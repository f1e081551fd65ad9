#pragma once

#include "backend/laser_slam/laser_slam_options.h"
#include "backend/output/smoothing_result.h"
#include "backend/scan_matching/weighted_point.h"
#include "frontend/geometry/se2.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <cstdint>
#include <vector>

namespace stripeslam {

// One 2D scan for the SLAM core: a laser scan, or a stripe submap (the
// stripe points of a few seconds, gathered into one frame by short-term
// odometry).
struct SlamScan {
  int64_t timestamp_ns = 0;
  SE2d odometry;  // dead-reckoned world_from_base
  Eigen::Vector2d sensor_in_base = Eigen::Vector2d::Zero();
  WeightedPoints2D match_points;  // in base
  std::vector<Eigen::Vector2f> hits_in_base;
  std::vector<Eigen::Vector2f> free_ends_in_base;
  // The odometry's own covariance of the motion from the previous scan;
  // without it the options' distance-based odometry sigmas are used.
  bool has_odometry_covariance = false;
  Eigen::Matrix3d odometry_covariance = Eigen::Matrix3d::Identity();
};

// 2D graph SLAM over time-ordered scans: keyframes by odometry motion,
// sequential scan-to-local-map matching, loop closures against older
// submaps verified by branch and bound and a consistency check, a pose
// graph with robust loop closures and a rejection pass; then a pose for
// every scan and a MapScan for each. Fills every field of SmoothingResult
// but `input` and `calibration_yaml`; the graph's vertices are keyframes.
SmoothingResult SmoothScans(std::vector<SlamScan> scans,
                            const LaserSlamOptions& options);

}  // namespace stripeslam
