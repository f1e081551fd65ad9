#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace stripeslam {

// The trackers' last check (floor_features.h, wall_features.h): the points
// a pair of frames tracked, each as a 2D point seen from frame a and from
// frame b, must agree on one rigid motion of the plane (the guess's
// error). Texture that is not where the tracker assumed it (a wall's foot
// taken for floor, a box in front of a wall) moves otherwise.
struct PlanarConsensusOptions {
  double max_disagreement_m = 0.006;
  double min_sample_separation_m = 0.03;  // a sample pair this far apart
  int rounds = 60;
  int min_inliers = 2;  // fewer agree: no consensus
  uint64_t seed = 1;
};

// Indices of the largest set of points whose b-side, moved by the rigid
// motion fitted to the set (least squares, refitted once), lands within
// max_disagreement_m of their a-side (RANSAC over pairs of points); empty
// when fewer than min_inliers agree.
std::vector<int> PlanarConsensus(const std::vector<Eigen::Vector2d>& a,
                                 const std::vector<Eigen::Vector2d>& b,
                                 const PlanarConsensusOptions& options = {});

}  // namespace stripeslam
