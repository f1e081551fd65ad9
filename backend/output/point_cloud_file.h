#pragma once

#include "backend/output/smoothing_result.h"

#include <string>
#include <vector>

namespace stripeslam {

// points.ply: every MapScan::points_in_base lifted into world by its scan's
// smoothed pose (x, y rotated and shifted, z kept), as binary little-endian
// PLY with float x, y, z vertex properties.
std::string FormatPointCloudPly(const std::vector<MapScan>& scans);

}  // namespace stripeslam
