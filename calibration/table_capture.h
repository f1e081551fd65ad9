#pragma once

#include "calibration/disparity_table_fit.h"

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// One frame of a table capture: the robot standing `distance_m` from a
// wall (or box) it faces, and the stripe's de-rotated pixel distance below
// the horizon there (median over the central columns).
struct TableCaptureFrame {
  int64_t timestamp_ns = 0;
  std::string image;
  double distance_m = 0;
  double pixel_below_horizon = 0;
  int stripe_columns = 0;  // central columns with a stripe
};

struct TableCapture {
  std::string distances_path;  // RUN/distances.csv
  std::vector<TableCaptureFrame> frames;
  // Per distance (increasing), the frames' pixels as trials: the input of
  // FitDisparityCurve.
  std::vector<DisparityObservation> observations;
};

// Reads a table capture (docs/calibration.md): a recorded-run folder (its
// camera, laser colour, chain, joints and ground give the horizon) plus
// RUN/distances.csv, `#timestamp [ns],distance [m]`, naming the frames
// taken at each known distance. Finds the stripe with StripeDetector.
// Throws InputError for a missing or malformed distances.csv, a timestamp
// that is not a frame of the run, no stripe in a frame's central columns,
// fewer than 4 distances, and distances whose pixels do not fall as the
// distance grows (inconsistent distances).
TableCapture ReadTableCapture(const std::string& run_folder);

// Per frame: distance, pixels below the horizon, stripe columns used.
std::string FormatTableCaptureReport(const TableCapture& capture);

}  // namespace stripeslam
