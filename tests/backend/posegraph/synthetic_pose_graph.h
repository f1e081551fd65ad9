#pragma once

#include "frontend/io/pose_graph_file.h"

#include <cstdint>
#include <map>

namespace stripeslam::testing {

// A robot driving `laps` times around a square of `side` unit steps; each
// pose after the first lap has a loop closure to the pose one lap earlier.
// Measurements carry noise drawn from each edge's own (non-diagonal)
// information with a seeded generator, so the chi2 optimum is ~3 per edge.
// The true poses go to `truth` (if given); graph.vertices stays empty.
PoseGraph2D MakeSquareLoopGraph(int side,
                                int laps,
                                uint32_t seed,
                                std::map<int, SE2d>* truth = nullptr);

// Appends false loop closures so they make up `outlier_fraction` of all loop
// closures afterwards: random vertex pairs (|i - j| > 1), measurements
// uniform in [-10, 10] m and [-pi, pi), information copied from a random
// true loop closure. Returns the number added.
int AddFalseLoopClosures(double outlier_fraction,
                         uint32_t seed,
                         PoseGraph2D* graph);

}  // namespace stripeslam::testing
