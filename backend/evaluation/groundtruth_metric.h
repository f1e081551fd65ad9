#pragma once

#include "backend/output/smoothing_result.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

struct WallSegment {
  Eigen::Vector2d a, b;
};

// The rigid 2D transform T minimising sum |truth_i - T estimate_i|^2 (closed
// form, no scale): truth_from_estimate.
SE2d AlignRigid2D(const std::vector<Eigen::Vector2d>& estimate,
                  const std::vector<Eigen::Vector2d>& truth);

struct MapMetric {
  int occupied_cells = 0;
  double precision = 0;  // occupied cells within tolerance of a true wall
  int wall_samples = 0;  // seen wall points (within 1.2 m of the path)
  double recall = 0;     // of those, within tolerance of an occupied cell
};

struct GroundTruthMetric {
  int count = 0;  // trajectory poses with a ground-truth pose
  SE2d truth_from_estimate;
  double ate_rmse_meters = 0;
  double rpe_per_meter = 0;  // mean translational error over 1 m segments
  int rpe_segments = 0;
  double end_drift_meters = 0;
  std::optional<MapMetric> map;

  nlohmann::json ToJson() const;
};

// Ground truth interpolated at the trajectory's timestamps, aligned by
// AlignRigid2D; ATE RMSE, RPE per metre (segments of >= 1 m of true path),
// the end drift. Throws std::invalid_argument with fewer than 2 matches.
GroundTruthMetric EvaluateAgainstGroundTruth(
    const std::vector<StampedPose>& trajectory,
    const std::vector<StampedPose>& groundtruth);

// Map precision / recall of an occupancy grid in ROS map_server form
// (map.yaml + its image) against true walls, after `truth_from_estimate`:
// precision = occupied cells whose centre is within `tolerance` of a wall;
// recall = wall points sampled every `sample_step`, within `seen_radius` of
// a ground-truth pose, that lie within `tolerance` of an occupied cell.
MapMetric EvaluateMap(const std::string& map_yaml_path,
                      const std::vector<WallSegment>& walls,
                      const std::vector<StampedPose>& groundtruth,
                      const SE2d& truth_from_estimate,
                      double tolerance_meters = 0.05,
                      double sample_step_meters = 0.01,
                      double seen_radius_meters = 1.2);

// RUN/groundtruth/data.csv and walls.csv readers (InputError on bad rows).
std::vector<StampedPose> ReadGroundTruthCsv(const std::string& path);
std::vector<WallSegment> ReadWallsCsv(const std::string& path);

}  // namespace stripeslam
