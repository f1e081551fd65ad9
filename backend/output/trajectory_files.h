#pragma once

#include "backend/output/smoothing_result.h"

#include <string>
#include <vector>

namespace stripeslam {

// trajectory.csv: "#timestamp [ns],x [m],y [m],theta [rad]", one row per
// pose, numbers printed to round-trip exactly.
std::string FormatTrajectoryCsv(const std::vector<StampedPose>& trajectory);

// Reads FormatTrajectoryCsv's output back. Throws InputError(file, line).
std::vector<StampedPose> ParseTrajectoryCsv(const std::string& text,
                                            const std::string& file);

// trajectory.tum: "timestamp[s] tx ty tz qx qy qz qw" with the timestamp
// printed exactly (9 decimals), z = 0 and the yaw as a unit quaternion
// about +z with qw >= 0.
std::string FormatTrajectoryTum(const std::vector<StampedPose>& trajectory);

// "1234567890.000000001" from nanoseconds, exact (negative times too).
std::string FormatSeconds(int64_t timestamp_ns);

}  // namespace stripeslam
