#pragma once

#include "backend/map/grid_geometry.h"
#include "backend/output/smoothing_result.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace stripeslam {

// How scans update the grid (docs/formats.md says why): two hits make a
// cell occupied (one stray hit stays below map_server's 0.65: a cell
// behind a wall is never crossed by a ray that could clear it), about four
// misses make it free, and the clamps (OctoMap's) keep every cell able to
// change its mind within a few scans.
struct OccupancyGridOptions {
  double resolution_meters = 0.05;
  double hit_probability = 0.64;  // P(occupied | ray ends in the cell)
  double miss_probability = 0.4;  // P(occupied | ray passes through)
  double min_probability = 0.12;  // clamps of the stored estimate
  double max_probability = 0.97;
  // Hits farther than this are treated as free space up to this range;
  // free-only ends are cut here too.
  double max_range_meters = 30.0;
  // Extra room added on each side when the grid grows, so that growing
  // happens rarely.
  double growth_margin_meters = 4.0;
  // Refuse to allocate more cells than this (a wild pose would otherwise
  // ask for a continent-sized map).
  int64_t max_cells = int64_t{400} * 1000 * 1000;

  // Throws std::invalid_argument naming the bad field.
  void Check() const;
};

enum class CellState { kUnknown, kFree, kOccupied };

// A log-odds occupancy grid on a flat array that grows as scans need.
// Each scan updates a cell at most once (a hit wins over the misses of the
// same scan), so the many rays that cross the cells near the sensor do not
// count as many observations.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(const OccupancyGridOptions& options = {});

  // Free along every ray, occupied at each hit (see MapScan).
  void InsertScan(const MapScan& scan);
  // Sizes the grid for all scans first, then inserts them in order.
  void InsertScans(const std::vector<MapScan>& scans);

  // Grows the grid (keeping its contents and cell alignment) so the box
  // [min, max] in world is inside it.
  void EnsureContains(const Eigen::Vector2d& min_in_world,
                      const Eigen::Vector2d& max_in_world);

  const GridGeometry& geometry() const { return geometry_; }
  const OccupancyGridOptions& options() const { return options_; }

  bool IsKnown(const Eigen::Vector2i& cell) const {
    return geometry_.Contains(cell) &&
           scan_stamps_[geometry_.FlatIndex(cell)] != 0;
  }
  // 0.5 for unknown cells and cells outside the grid.
  double Probability(const Eigen::Vector2i& cell) const;
  float LogOdds(const Eigen::Vector2i& cell) const {
    return geometry_.Contains(cell) ? log_odds_[geometry_.FlatIndex(cell)]
                                    : 0.0f;
  }
  // Occupied when p > occupied_threshold, free when p < free_threshold,
  // unknown otherwise or never observed (map_server's trinary rule).
  CellState Classify(const Eigen::Vector2i& cell,
                     double occupied_threshold = 0.65,
                     double free_threshold = 0.196) const;

  // The smallest cell box holding every observed cell; false if none.
  bool KnownBounds(Eigen::Vector2i* min_cell, Eigen::Vector2i* max_cell) const;

  // Cell updates done so far (every cell a ray visited), for benchmarks.
  uint64_t cells_visited() const { return cells_visited_; }
  // Hits or ends skipped because a coordinate was not finite.
  int64_t skipped_points() const { return skipped_points_; }

 private:
  struct Ray {
    Eigen::Vector2d end_in_cells;
    bool hit;  // occupied at the end (else free up to and including it)
  };
  void PrepareRays(const MapScan& scan);
  void StartNewScan();
  void CastFreeRay(const Eigen::Vector2d& start_in_cells,
                   const Eigen::Vector2d& end_in_cells,
                   bool include_end);

  OccupancyGridOptions options_;
  GridGeometry geometry_;
  std::vector<float> log_odds_;
  // The number of the last scan that updated each cell; 0 = never observed.
  std::vector<uint16_t> scan_stamps_;
  uint16_t current_stamp_ = 0;
  float hit_log_odds_, miss_log_odds_, min_log_odds_, max_log_odds_;
  uint64_t cells_visited_ = 0;
  int64_t skipped_points_ = 0;
  // Scratch of the scan being inserted (kept to avoid reallocation).
  std::vector<Ray> rays_;
  Eigen::Vector2d sensor_in_world_;
};

// log(p / (1 - p)) and its inverse.
double ProbabilityToLogOdds(double probability);
double LogOddsToProbability(double log_odds);

}  // namespace stripeslam
