#pragma once

#include "backend/laser_slam/laser_slam_options.h"
#include "backend/output/smoothing_result.h"
#include "frontend/io/carmen_log.h"

namespace stripeslam {

// Smooths a 2D laser log: keyframes by odometry motion, sequential
// scan-to-local-map matching, loop closures against older submaps verified
// by branch and bound and a consistency check, a pose graph with robust loop
// closures and a rejection pass; then a pose for every laser message and a
// MapScan for each. Fills every field of SmoothingResult but
// calibration_yaml (a 2D laser has no camera).
SmoothingResult SmoothCarmenLog(const CarmenLog& log,
                                const LaserSlamOptions& options);

}  // namespace stripeslam
