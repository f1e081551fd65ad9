#pragma once

#include "frontend/geometry/se2.h"
#include "frontend/io/pose_graph_file.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

// One pose of a trajectory: `world_from_base` at a time.
struct StampedPose {
  int64_t timestamp_ns = 0;
  SE2d world_from_base;
};

// A scan, ready to be drawn into an occupancy grid: the smoothed pose and
// the measured points in `base`.
struct MapScan {
  int64_t timestamp_ns = 0;
  SE2d world_from_base;
  // Where the rays start, in base (the laser or camera position).
  Eigen::Vector2d sensor_in_base = Eigen::Vector2d::Zero();
  // Obstacle hits: free along the ray, occupied at the end.
  std::vector<Eigen::Vector2f> hits_in_base;
  // Free-space-only rays: no return (max range) or a floor hit of the
  // stripe; free along the ray up to the end, nothing occupied.
  std::vector<Eigen::Vector2f> free_ends_in_base;
  // 3D points (stripe points lifted into base) for the PLY export; empty
  // for 2D lasers.
  std::vector<Eigen::Vector3f> points_in_base;
};

// Everything `smooth` produced, from which every output file of
// docs/formats.md (the shared output contract) is written, and which the
// result folder keeps so `stripeslam export` can re-render without solving.
struct SmoothingResult {
  std::string input;  // what was smoothed
  // The smoothed pose of every processed frame, in time order.
  std::vector<StampedPose> trajectory;
  // The same frames before smoothing (odometry only), for reports.
  std::vector<StampedPose> initial_trajectory;
  std::vector<MapScan> scans;
  PoseGraph2D graph;  // keyframe poses and every constraint, smoothed
  // calibration.yaml as written (absent for inputs without a camera).
  std::optional<std::string> calibration_yaml;
  // report.json contents (input counts, constraints by kind, costs, solver
  // summary, timings per stage, peak memory). Optional
  // "residuals": {kind: [normalized residuals]} (e.g. "odometry",
  // "point_to_line", "loop_closure") feeds report.html's histograms.
  nlohmann::json report;
};

}  // namespace stripeslam
