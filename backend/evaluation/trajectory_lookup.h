#pragma once

#include "backend/output/smoothing_result.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace stripeslam {

// The pose of a time-sorted trajectory at `timestamp_ns`: the nearest pose
// when one lies within `exact_tolerance_ns`, otherwise interpolated between
// the two bracketing poses when they are at most `max_gap_ns` apart
// (linear in x, y and the wrapped angle); nullopt outside.
std::optional<SE2d> PoseAt(const std::vector<StampedPose>& trajectory,
                           int64_t timestamp_ns,
                           int64_t exact_tolerance_ns = 1000000,
                           int64_t max_gap_ns = 1000000000);

}  // namespace stripeslam
