#pragma once

#include "backend/map/occupancy_grid.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// How map_server turns pixels into cell values (the YAML's `mode`).
enum class RosMapMode { kTrinary, kScale, kRaw };

// A map read back by ROS map_server's rules (map.yaml + its image): the
// yaml's fields and the cells as nav_msgs/OccupancyGrid data would hold
// them.
struct RosMap {
  std::string yaml_path;
  std::string image_path;  // resolved: relative paths are to the yaml's folder
  double resolution_meters = 0;
  // The world pose of the lower-left corner of the lower-left pixel.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // x, y, yaw
  bool negate = false;
  double occupied_thresh = 0;
  double free_thresh = 0;
  RosMapMode mode = RosMapMode::kTrinary;
  int width = 0, height = 0;
  // Per cell, row 0 = the BOTTOM row (the OccupancyGrid message's order):
  // trinary and scale: -1 unknown, 0 free, 100 occupied (scale: 1..99 in
  // between); raw: the pixel value 0..255.
  std::vector<int16_t> values;

  int16_t ValueAt(int column, int row_from_bottom) const {
    return values[static_cast<size_t>(row_from_bottom) * width + column];
  }
  // Occupied: value 100; free: 0; else unknown (raw mode: always unknown,
  // map_server gives no classes there).
  CellState StateAt(int column, int row_from_bottom) const;
  // The world position of a cell's centre (origin yaw applied).
  Eigen::Vector2d CellCenterInWorld(int column, int row_from_bottom) const;
};

// Reads map.yaml and the image it names by map_server's rules: `image`,
// `resolution`, `origin: [x, y, yaw]`, `negate`, `occupied_thresh`,
// `free_thresh` required; `mode` optional (trinary, the default, scale or
// raw). The image must be a PGM (P5 or P2, maxval up to 65535); a pixel's
// colour c (scaled to 0..255) gives p = (255 - c) / 255 (c / 255 with
// negate), occupied when p > occupied_thresh, free when p < free_thresh.
// Throws InputError naming the file (and the YAML line) for anything bad.
RosMap ReadRosMap(const std::string& yaml_path);

// The parts, for tests and fuzzing: the YAML text (image path resolved
// against `yaml_path`'s folder, not read), and a PGM's bytes.
RosMap ParseRosMapYaml(const std::string& yaml_text,
                       const std::string& yaml_path);
struct PgmImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // row 0 = top, scaled to 0..255
};
PgmImage ParsePgm(const std::string& bytes, const std::string& path);
// Fills `map->values` (and its size) from `image` by the map's rules.
void ApplyMapServerRules(const PgmImage& image, RosMap* map);

}  // namespace stripeslam
