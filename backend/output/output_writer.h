#pragma once

#include "backend/map/occupancy_grid.h"
#include "backend/output/smoothing_result.h"

#include <string>
#include <vector>

namespace stripeslam {

struct OutputOptions {
  // Occupancy grid cell size, 0.01 to 1 m.
  double resolution_meters = 0.05;
  // Hits farther than this are drawn as free space only (see
  // OccupancyGridOptions::max_range_meters).
  double max_range_meters = 30.0;
  // "all", or a comma-separated list of: pgm (map.pgm + map.yaml), png,
  // csv (trajectory.csv), tum, g2o, ply (points.ply), calibration, report.
  // "all" writes points.ply only when some scan has 3D points.
  std::string formats = "all";
  // Also write OUT/result/ (the state `stripeslam export` reads).
  bool write_saved_state = true;
  // True (smooth): the result is a new one, so every earlier stripeslam
  // output in OUT that it does not write is stale and removed (OUT/result/
  // too when write_saved_state is false). False (export re-rendering the
  // saved result): outputs of the formats not asked for are of the same
  // result and stay.
  bool new_result = true;
  // The grid's sensor model; its resolution and max range are replaced by
  // the two fields above.
  OccupancyGridOptions grid;
  // map.png is enlarged until its longer side has this many pixels.
  int png_min_size_pixels = 800;

  // Throws std::invalid_argument naming an unknown format or bad value.
  void Check() const;
};

// What WriteSmoothingOutputs wrote, for messages and tests.
struct OutputSummary {
  std::vector<std::string> files;  // paths, in the order written
  int map_width_cells = 0, map_height_cells = 0;
  double map_seconds = 0;  // building the grid
};

// Writes every requested file of docs/formats.md into `out_dir` (created if
// missing), each atomically (temporary name, then rename). The report gets
// a "map" section (size, origin, cell counts, timing) and "outputs" (every
// output of this result in `out_dir`) added. Outputs of an earlier run in
// `out_dir` (named by its report.json "outputs", or any output name when
// it holds result/manifest.json) that this result does not give for a
// requested format are removed (e.g. calibration.yaml when the result has
// no camera); other files are never touched. Nothing changes in `out_dir`
// when the options or the map are refused. Throws std::invalid_argument
// for bad options and std::runtime_error when a file cannot be written.
void WriteSmoothingOutputs(const SmoothingResult& result,
                           const std::string& out_dir,
                           const OutputOptions& options,
                           OutputSummary* summary = nullptr);

// Builds the occupancy grid of a result with `options`' resolution, range
// and sensor model.
OccupancyGrid BuildOccupancyGrid(const SmoothingResult& result,
                                 const OutputOptions& options);

}  // namespace stripeslam
