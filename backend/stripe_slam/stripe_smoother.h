#pragma once

#include "backend/output/smoothing_result.h"
#include "backend/stripe_slam/stripe_slam_options.h"

#include <string>

namespace stripeslam {

// Smooths a recorded run (docs/formats.md) in one Ceres problem: submap
// keyframe poses, the laser plane, the camera-mount rotation, the ground
// bias and the odometry scale/drift, from odometry, floor-hit,
// point-to-line and loop-closure residuals, re-associated over EM rounds.
// Throws InputError for an unreadable run, or when no frame is usable.
SmoothingResult SmoothRecordedRun(const std::string& run_folder,
                                  const StripeSmoothingOptions& options);

}  // namespace stripeslam
