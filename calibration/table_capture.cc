#include "calibration/table_capture.h"

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/horizon.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/util/median.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace stripeslam {
namespace {

// The wall the robot faces fills the middle of the image; the sides may
// see the floor or the box's edges.
constexpr double kCentralFraction = 1.0 / 3.0;
constexpr int kMinCentralColumns = 5;

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f mm", metres * 1e3);
  return text;
}

}  // namespace

TableCapture ReadTableCapture(const std::string& run_folder) {
  const RecordedRun run = ReadRecordedRun(run_folder);
  TableCapture capture;
  capture.distances_path =
      (std::filesystem::path(run_folder) / "distances.csv").string();
  const std::string& path = capture.distances_path;
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path,
                     0,
                     "missing: a table capture needs distances.csv with "
                     "'#timestamp [ns],distance [m]', one row per frame "
                     "taken at a known distance from the wall");
  }
  const CsvFile csv = ReadCsvFile(path);
  ExpectHeader(csv, {"timestamp [ns]", "distance [m]"});
  std::map<int64_t, size_t> frame_of;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    frame_of[run.frames[i].timestamp_ns] = i;
  }
  StripeDetectorOptions detector_options;
  try {
    detector_options.color = LaserColor::Parse(run.laser.color);
  } catch (const std::invalid_argument&) {
    throw InputError(run_folder + "/laser0/sensor.yaml",
                     0,
                     "color '" + run.laser.color +
                         "' is not red, green, blue or a hue in degrees");
  }
  const StripeDetector detector(detector_options);
  std::map<int64_t, int> seen;
  for (const CsvRow& row : csv.rows) {
    TableCaptureFrame frame;
    frame.timestamp_ns = ParseInt64Field(csv, row, 0);
    frame.distance_m = ParseDoubleField(csv, row, 1);
    if (!(frame.distance_m > 0)) {
      throw InputError(path, row.line, "the distance must be positive metres");
    }
    if (!seen.emplace(frame.timestamp_ns, row.line).second) {
      throw InputError(path,
                       row.line,
                       "inconsistent distances: timestamp " +
                           std::to_string(frame.timestamp_ns) +
                           " is listed twice (also on line " +
                           std::to_string(seen[frame.timestamp_ns]) + ")");
    }
    const auto found = frame_of.find(frame.timestamp_ns);
    if (found == frame_of.end()) {
      throw InputError(path,
                       row.line,
                       "timestamp " + std::to_string(frame.timestamp_ns) +
                           " is not a frame of cam0/data.csv");
    }
    const size_t index = found->second;
    frame.image = run.ImagePath(index);
    std::string why;
    const auto image = LoadFrameImage(run, index, &why);
    if (!image) throw InputError(frame.image, 0, why);
    const PinholeCamera camera =
        run.camera.camera.Scaled(image->cols, image->rows);
    const Rigid3d base_from_camera =
        BaseFromBody(run.GroundAt(frame.timestamp_ns)) *
        run.config.chain.BodyFromCamera(run.JointsAt(frame.timestamp_ns));
    const Horizon horizon = ComputeHorizon(camera, base_from_camera);
    if (!horizon.valid) {
      throw InputError(
          frame.image, 0, "the camera looks straight up or down: no horizon");
    }
    const double low = image->cols * (0.5 - 0.5 * kCentralFraction);
    const double high = image->cols * (0.5 + 0.5 * kCentralFraction);
    std::vector<double> below;
    for (const StripeDetection& d : detector.Detect(*image).detections) {
      if (d.u < low || d.u > high) continue;
      const double pixels = horizon.DistanceBelow(camera, {d.u, d.v});
      if (std::isfinite(pixels)) below.push_back(pixels);
    }
    frame.stripe_columns = static_cast<int>(below.size());
    if (frame.stripe_columns < kMinCentralColumns) {
      throw InputError(frame.image,
                       0,
                       "no stripe in the central columns (" +
                           std::to_string(frame.stripe_columns) +
                           " found): the laser must cross the wall in front "
                           "of the robot; check laser0's color and the "
                           "exposure");
    }
    frame.pixel_below_horizon = UpperMedianInPlace(&below);
    capture.frames.push_back(frame);
  }

  std::map<double, DisparityObservation> by_distance;
  for (const TableCaptureFrame& frame : capture.frames) {
    DisparityObservation& obs = by_distance[frame.distance_m];
    obs.range_m = frame.distance_m;
    obs.pixels.push_back(frame.pixel_below_horizon);
    if (obs.line == 0) obs.line = static_cast<int>(seen[frame.timestamp_ns]);
  }
  if (by_distance.size() < 4) {
    throw InputError(
        path,
        0,
        "too few distances: " + std::to_string(by_distance.size()) +
            " distinct, need at least 4 to fit the 3-parameter "
            "curve and check it; stand the robot at 6 or more "
            "distances across the range it will measure");
  }
  const DisparityObservation* previous = nullptr;
  double previous_mean = 0;
  for (auto& [distance, obs] : by_distance) {
    double mean = 0;
    for (double p : obs.pixels) mean += p;
    mean /= obs.pixels.size();
    // Farther walls are nearer the horizon: the pixels must fall.
    if (previous && mean >= previous_mean) {
      throw InputError(path,
                       obs.line,
                       "inconsistent distances: " + Millimetres(distance) +
                           " gives the stripe " + std::to_string(mean) +
                           " px below the horizon but the nearer " +
                           Millimetres(previous->range_m) + " gives " +
                           std::to_string(previous_mean) +
                           " px; check the distances of these frames");
    }
    previous = &obs;
    previous_mean = mean;
    capture.observations.push_back(obs);
  }
  return capture;
}

std::string FormatTableCaptureReport(const TableCapture& capture) {
  std::string out =
      "frame                 distance [mm]  px below horizon  columns\n";
  for (const TableCaptureFrame& frame : capture.frames) {
    char line[200];
    std::snprintf(line,
                  sizeof(line),
                  "%-20s  %13.1f  %16.3f  %7d\n",
                  std::filesystem::path(frame.image).filename().c_str(),
                  frame.distance_m * 1e3,
                  frame.pixel_below_horizon,
                  frame.stripe_columns);
    out += line;
  }
  return out;
}

}  // namespace stripeslam
