#pragma once

#include "backend/map/grid_geometry.h"
#include "backend/map/occupancy_grid.h"
#include "backend/output/smoothing_result.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace stripeslam {

// The part of a grid that an image shows: `geometry` is the image's own
// grid (cell (0, 0) = lower-left pixel), whose cell (i, j) is cell
// `first_cell_in_grid + (i, j)` of the source grid.
struct MapCrop {
  GridGeometry geometry;
  Eigen::Vector2i first_cell_in_grid = Eigen::Vector2i::Zero();
};

// The observed cells plus `border_cells` of unknown on each side (a 1x1
// unknown image at the origin when nothing was observed).
MapCrop CropToKnown(const OccupancyGrid& grid, int border_cells);

// map_server's trinary thresholds, written to map.yaml and used to classify
// cells into 0 (occupied), 254 (free) and 205 (unknown).
struct RosMapThresholds {
  double occupied = 0.65;
  double free = 0.196;
};

// 8-bit binary PGM (P5), row 0 = the TOP row of the map.
std::string FormatPgm(const OccupancyGrid& grid,
                      const MapCrop& crop,
                      const RosMapThresholds& thresholds);

// map_server's YAML; `origin` is the world pose of the lower-left corner
// of the lower-left pixel, yaw 0.
std::string FormatMapYaml(const MapCrop& crop,
                          const std::string& image_file_name,
                          const RosMapThresholds& thresholds);

// map.png for people: the grid in grey (unknown a flat mid grey), the
// initial trajectory faint, the smoothed one in colour, start/end markers,
// a labelled scale bar. Small maps are enlarged (nearest neighbour) so the
// longer side has at least `min_size_pixels`. Returns the PNG bytes.
std::string RenderMapPng(const OccupancyGrid& grid,
                         const MapCrop& crop,
                         const std::vector<StampedPose>& smoothed,
                         const std::vector<StampedPose>& initial,
                         int min_size_pixels = 800);

// The scale bar's length: 1, 2 or 5 x 10^k metres, the largest not above
// `max_meters`.
double NiceScaleBarMeters(double max_meters);

}  // namespace stripeslam
