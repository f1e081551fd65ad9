#pragma once

#include "backend/scan_matching/weighted_point.h"
#include "frontend/geometry/angle.h"
#include "frontend/geometry/se2.h"

namespace stripeslam {

// The incremental pass places each new stretch of keyframes by odometry
// from the solved past. In a turn the walk's yaw rate is off by its turn
// gain (5-14 % on simulated runs: 5-12 degrees per corner), which puts the
// new walls 5-15 cm from the mapped ones, outside the association radius,
// so the window solve never sees the error. A correlative match of the new
// stretch's wall points against the recent past's, pivoting on the last
// solved keyframe, brings them back within reach first.
struct StepAlignmentOptions {
  double angular_window_radians = DegreesToRadians(12.0);
  double angular_step_radians = DegreesToRadians(0.25);
  // A stripe stretch sees little wall and a match slides it back onto the
  // mapped part (docs/architecture.md), so the window is small; rotation
  // only (0) measured no better (48 runs: 0.0462 against 0.0449 m).
  double linear_window_meters = 0.05;
  double resolution_meters = 0.01;
  double sigma_meters = 0.02;
  double voxel_meters = 0.01;
  // Fewer points on either side: nothing to match, no correction.
  int min_points = 40;
  // The match must beat the odometry placement's score by this much (the
  // score is the mean likelihood of the points, in [0, 1]).
  double min_score_gain = 0.05;
};

struct StepAlignment {
  bool applied = false;
  // Apply to the stretch's poses as correction * world_from_base.
  SE2d correction;
  double initial_score = 0.0;
  double score = 0.0;
};

// Matches `stretch_in_world` (the new keyframes' wall points at their
// odometry placement) against `past_in_world` around `pivot`, the last
// solved keyframe's pose.
StepAlignment AlignStretchToPast(const WeightedPoints2D& past_in_world,
                                 const WeightedPoints2D& stretch_in_world,
                                 const SE2d& pivot,
                                 const StepAlignmentOptions& options = {});

}  // namespace stripeslam
