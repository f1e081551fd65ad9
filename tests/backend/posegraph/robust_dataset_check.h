#pragma once

#include <string>

namespace stripeslam::testing {

// The SE-Sync benchmark graphs in ../shared/data.
inline const char kSeSyncGraphs[] = "../shared/data/posegraph-2d-sesync/";

// Robust mode on SE-Sync graph `file` with false loop closures
// (AddFalseLoopClosures, seed 2024) making up `outlier_fraction` of all loop
// closures: the true edges' chi2 stays within 1% of the clean optimum and
// every added one is among the rejected (gtest expectations).
void ExpectRobustOnSeSyncGraph(const std::string& file,
                               double outlier_fraction);

}  // namespace stripeslam::testing
