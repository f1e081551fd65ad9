#pragma once

#include "frontend/io/recorded_run.h"
#include "frontend/range/range_model.h"
#include "frontend/stripe/stripe_detector.h"
#include "simulation/simulate_run.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace stripeslam::testing {

// The true stripe in one image column of a simulated frame: where the true
// camera's ray meets the true laser plane on the surface it hits, counted
// only where the emitter lights that point (no shadow, inside the fan,
// facing it), as the renderer draws it.
struct TrueStripeColumn {
  double row = 0;                // pixels, centres at integers
  Eigen::Vector2d xy_in_base;    // the lit point, metres
  bool near_depth_edge = false;  // another surface within 3 rows
  bool on_floor = false;         // the lit point is on the floor
};

// A simulated run read back with its images decoded and the true stripe
// of every column of every frame (NaN row: no visible stripe).
struct SimulatedStripeFrames {
  SimulationOptions options;
  SimulationTruth truth;
  RecordedRun run;
  std::vector<cv::Mat> images;
  std::vector<std::vector<double>> true_rows;  // frame, column; NaN = none
  std::vector<std::vector<TrueStripeColumn>> true_columns;
  std::unique_ptr<RangeModel> true_model;  // triangulation, true values
};

// Renders `options` into `dir` and computes the truth above.
SimulatedStripeFrames MakeSimulatedStripeFrames(
    const SimulationOptions& options, const std::string& dir);

// Scores of a stripe extractor against SimulatedStripeFrames: a detection
// within 1 px of the true row is found, any other is false.
struct StripeScore {
  int visible = 0, found = 0, false_detections = 0, ranged = 0;
  double row_squares = 0, row_sum = 0, range_squares = 0;
  double DetectedFraction() const {
    return double(found) / std::max(1, visible);
  }
  double FalseFraction() const {
    return double(false_detections) / std::max(1, found + false_detections);
  }
  double RowRms() const { return std::sqrt(row_squares / std::max(1, found)); }
  double RowBias() const { return row_sum / std::max(1, found); }
  double RangeRmsMm() const {
    return 1e3 * std::sqrt(range_squares / std::max(1, ranged));
  }
  void Add(const StripeScore& other);
};

// One frame's detections (u = column, v = row). Range error: the detected
// pixel through the true model (true joints, reported attitude minus its
// bias) vs the true lit point, over points 0.25-0.9 m from the base.
// `skip_near_edges` leaves columns near a depth edge out of every count.
StripeScore ScoreFrame(const SimulatedStripeFrames& frames,
                       size_t frame,
                       const std::vector<StripeDetection>& detections,
                       bool skip_near_edges = false);

}  // namespace stripeslam::testing
