#pragma once

#include "frontend/geometry/se2.h"

#include <Eigen/Core>

#include <vector>

namespace stripeslam {

struct PointToLineOptions {
  // Points within this distance (along the beam order) of each other shape
  // the local line of a map point.
  double normal_radius_meters = 0.3;
  int normal_half_window = 6;  // beams either side considered
  // A map point's line is kept when its spread across the line is below
  // this fraction of the spread along it (a corner or clutter has none).
  double max_normal_flatness = 0.1;
  // Correspondences: nearest map point within this distance; a Huber loss
  // of this width on the point-to-line distance.
  double max_correspondence_meters = 0.15;
  double huber_meters = 0.02;
  int max_iterations = 12;
  // Fewer matched points than this fraction of the scan: no result.
  double min_matched_fraction = 0.4;
};

// Map points with the normal of the line through their scan neighbours,
// hashed on a coarse grid for nearest-neighbour queries.
class PointToLineMap {
 public:
  struct Line {
    Eigen::Vector2d point;
    Eigen::Vector2d normal;  // unit
  };

  // Scan s: points and their normals (FitScanNormals) in its own frame,
  // placed by world_from_scan[s]; points without a normal are left out.
  // `cell_meters`: the hash cell, the largest query distance.
  PointToLineMap(
      const std::vector<const std::vector<Eigen::Vector2d>*>& points,
      const std::vector<const std::vector<Eigen::Vector2d>*>& normals,
      const std::vector<SE2d>& world_from_scan,
      double cell_meters);

  bool empty() const { return lines_.empty(); }
  size_t size() const { return lines_.size(); }
  // Nearest line point within `max_distance`, nullptr if none.
  const Line* Nearest(const Eigen::Vector2d& point_in_world,
                      double max_distance) const;

 private:
  std::vector<Line> lines_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_ = 0.15;
  int width_ = 0, height_ = 0;
  std::vector<int> cell_start_;  // CSR over cells, size width*height+1
  std::vector<int> cell_lines_;
};

struct PointToLineResult {
  bool success = false;
  SE2d world_from_scan;
  int matched = 0;
  double rms_meters = 0.0;  // of the matched point-to-line distances
  // Gauss-Newton Hessian sum_i w_i J_i^T J_i (J_i: d distance / d (x, y,
  // theta) of the world pose) of the last iteration, Huber weights w_i.
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

// Fits the local lines of one scan's points (in beam order): one entry per
// point, normal zero where no line is found.
std::vector<Eigen::Vector2d> FitScanNormals(
    const std::vector<Eigen::Vector2d>& points,
    const PointToLineOptions& options);

// Point-to-line ICP (Gauss-Newton with a Huber loss, correspondences
// re-found each iteration) of `points_in_scan` against `map`, from
// `initial_world_from_scan`.
PointToLineResult RefinePointToLine(
    const PointToLineMap& map,
    const std::vector<Eigen::Vector2d>& points_in_scan,
    const SE2d& initial_world_from_scan,
    const PointToLineOptions& options);

}  // namespace stripeslam
