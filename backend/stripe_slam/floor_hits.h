#pragma once

#include "backend/stripe_slam/stripe_observation.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/range/stripe_geometry.h"

#include <cstdint>
#include <vector>

namespace stripeslam {

struct FloorHitSearchOptions {
  // Only rays meeting the floor this close to the camera are candidates.
  double max_floor_distance_m = 1.6;
  // A candidate within this distance of the plane is a floor hit.
  double inlier_distance_m = 0.003;
  // The plane found must stay within these of the prior plane.
  double max_tilt_from_prior_rad = 0.25;
  double max_offset_from_prior_m = 0.02;
  // A plane that puts more than this fraction of the candidates' floor
  // points more than violation_distance_m before it (stripes under the
  // floor) is impossible. At the true plane such points are noise: at most
  // 7 of 105 k candidates on seeds 73, 101 and 203, against 1.4-5 % for the
  // tilted planes that collect a hallway's wall points (seed 101 loop).
  double violation_distance_m = 0.006;
  double max_violation_fraction = 0.005;
  int ransac_iterations = 2000;
  // Up to this many rounds of ransac_iterations triples; the rounds after
  // the first are drawn only while no plane has enough inliers (a far
  // floor: 6 % of the candidates on the seed-101 loop).
  int ransac_rounds = 4;
  // Triples take their third point from a frame at most this many frames
  // away from the first two's.
  int neighbour_frames = 30;
  // Hypotheses are ranked on about this many candidates; this many of the
  // best are scored on all of them.
  int scoring_subset = 4000;
  int finalists = 8;
  int min_inliers = 200;
  // ... and at least this fraction of the candidates: a run whose laser
  // meets the floor out of range has no floor hits, and a plane through a
  // few coincidental wall points must not replace the prior. A shallow
  // laser meets the floor far away: 6-15 % of the candidates.
  double min_inlier_fraction = 0.05;
  // Planes are ranked by their inliers' closeness, sum(1 - (distance /
  // inlier_distance_m)^2) (MSAC's truncated quadratic); false ranks them by
  // inlier count (plain RANSAC), for comparison.
  bool score_by_closeness = true;
  uint32_t seed = 1;
};

struct FloorHitSearch {
  bool found = false;
  std::vector<bool> floor_hit;  // per observation
  LaserPlaned plane;            // in the laser's frame, fitted to the hits
  int candidates = 0;
  int inliers = 0;
  double rms_m = 0;
  int rounds = 0;  // rounds of ransac_iterations draws made
};

// Finds the stripe points that lie on the floor without knowing any pose or
// the laser plane: the camera ray of every pixel meets the floor, whose place
// relative to the camera the chain and the ground estimate give metrically.
// For a floor hit that meeting point lies on the laser plane, which is
// rigid in the laser's frame; for a wall hit it lies behind the wall, off
// the plane by (t_floor / t_wall - 1) d. RANSAC over the meeting points in
// the laser's frame finds the plane and its inliers, the floor hits. The
// fitted plane is a metric estimate of the laser plane (under the given
// mount and ground bias).
FloorHitSearch FindFloorHits(const StripeGeometry& geometry,
                             const std::vector<StripeObservation>& observations,
                             const double* mount,
                             const double* ground_bias,
                             const LaserPlaned& prior_plane,
                             const FloorHitSearchOptions& options);

// Clears the floor hits within `margin` observations of a wall point
// (`wall`) of the same frame; a frame's observations are contiguous and in
// column order. Where the stripe climbs from the floor onto a wall, the
// first wall columns sit millimetres above the floor, inside any floor band
// and always above the floor: taken for floor hits they lift the floor, and
// with it the plane offset and the body height that the floor ties
// together.
void ClearFloorHitsNextToWalls(
    const std::vector<StripeObservation>& observations,
    const std::vector<bool>& wall,
    int margin,
    std::vector<bool>* floor);

}  // namespace stripeslam
