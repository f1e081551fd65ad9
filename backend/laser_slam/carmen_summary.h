#pragma once

#include <string>
#include <utility>
#include <vector>

namespace stripeslam {

// Facts about a CARMEN log for `stripeslam inspect`: messages by kind,
// time span, scan rate, beams per scan and angular resolution, range limits,
// odometry path length, and problems (non-increasing timestamps, scans with
// no valid return). Throws InputError like ReadCarmenLog.
std::vector<std::pair<std::string, std::string>> InspectCarmenLog(
    const std::string& path);

}  // namespace stripeslam
