#pragma once

#include "backend/scan_matching/likelihood_grid.h"
#include "backend/scan_matching/point_to_line_matcher.h"
#include "backend/scan_matching/scan_matcher.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace stripeslam {

// Every threshold of the CARMEN laser pipeline, with its default. The YAML
// layout mirrors the struct (docs/laser_slam.md lists every key).
struct LaserSlamOptions {
  // Scans.
  double min_range_meters = 0.05;
  // Hits farther than this are not used for matching or the map (SICK
  // readings beyond ~30 m are mostly spurious indoors).
  double max_usable_range_meters = 30.0;
  // A no-return beam clears free space up to this range, marks nothing.
  double free_ray_range_meters = 5.0;
  // One point per cell of this size goes into the matcher.
  double voxel_filter_meters = 0.05;

  // Keyframes: a new one after this much odometry motion.
  double keyframe_distance_meters = 0.2;
  double keyframe_rotation_radians = DegreesToRadians(10.0);

  // Sequential matching against the last `local_map_keyframes` keyframes.
  int local_map_keyframes = 25;
  LikelihoodGridOptions grid;
  ScanMatcherOptions sequential;
  // Sequential matching on/off: off keeps odometry between keyframes
  // (stripe submaps overlap too little for an unbiased match).
  bool sequential_matching = true;
  // Then point-to-line ICP of the keyframe's hits against the lines of the
  // same local-map keyframes (`point_to_line` options).
  bool sequential_point_to_line = true;
  // Then the edge's information from the point-to-line Hessian instead:
  // H / sequential_point_to_line_sigma_meters^2 (neighbouring beams are
  // correlated, so the sigma is above the range noise), covariance floored
  // by sequential.min_sigma_*.
  bool sequential_point_to_line_information = true;
  double sequential_point_to_line_sigma_meters = 0.03;

  // Odometry edges (always added, weak): sigma = base + rate * motion.
  double odometry_sigma_meters = 0.05;
  double odometry_sigma_per_meter = 0.1;
  double odometry_sigma_radians = DegreesToRadians(2.0);
  double odometry_sigma_radians_per_radian = 0.1;

  // Loop closure.
  bool loop_closure = true;
  int loop_closure_every_n_keyframes = 2;
  // Candidate submaps: centred on every `submap_stride` keyframes, made of
  // the keyframes within +-submap_half_keyframes of the centre.
  int submap_stride = 5;
  int submap_half_keyframes = 10;
  // Only submaps this far back in keyframes and in travelled distance.
  int loop_min_keyframe_gap = 30;
  double loop_min_travel_gap_meters = 5.0;
  // Search radius: base + drift_per_meter * travel since the candidate,
  // capped; the pose uncertainty grows with the travel between them.
  double loop_search_radius_meters = 1.0;
  double loop_drift_per_meter = 0.03;
  double loop_max_search_radius_meters = 4.0;
  double loop_angular_window_radians = DegreesToRadians(30.0);
  int loop_max_candidates = 3;
  double loop_min_score = 0.55;
  // Geometric consistency: the previous `loop_consistency_keyframes`
  // keyframes, placed by the closure and their odometry, must match the same
  // submap within these tolerances.
  int loop_consistency_keyframes = 2;
  // The loop-closure query: the keyframe and this many before it, gathered
  // in its frame (a stripe submap alone is a thin slice of wall).
  int loop_query_keyframes = 0;
  double loop_consistency_meters = 0.1;
  double loop_consistency_radians = DegreesToRadians(3.0);
  // Refine a verified loop closure by point-to-line ICP of the keyframe's
  // hits against the lines of the submap's keyframes (scans without hits,
  // e.g. stripe submaps, stay as matched).
  bool loop_point_to_line = true;
  // Its information then from the ICP Hessian as for sequential edges
  // (sequential_point_to_line_sigma_meters), times loop_information_scale.
  bool loop_point_to_line_information = false;
  // Information of a loop closure = matcher information * this.
  double loop_information_scale = 1.0;

  // Pose graph: Cauchy loss on loop closures, then a rejection pass on
  // chi2 = e^T Omega e above the threshold (3 dof, 99.9 %: 16.27).
  double loop_loss_scale = 1.0;
  double rejection_chi2 = 16.27;
  int optimize_every_n_loop_closures = 5;
  int max_iterations = 100;
  int num_threads = 1;

  // Non-keyframe scans: refine each against the final map of its nearest
  // keyframes (otherwise their pose is interpolated from the keyframes).
  bool refine_all_scans = true;
  // With refine_all_scans: then point-to-line ICP of every scan's hits
  // against the lines of the hits of the keyframes within
  // +-refinement_half_keyframes in the solved graph (the likelihood grid
  // blurs walls by its cell and sigma; lines do not). Keyframes too, against
  // their neighbours without themselves.
  bool point_to_line_refinement = true;
  bool refine_keyframes = true;
  int refinement_half_keyframes = 10;
  // Passes > 1 rebuild the line maps from the previous pass's refined
  // keyframes (all at once, so the order does not matter).
  int refinement_passes = 2;
  // Also the lines of up to this many keyframes of other visits whose pose
  // lies within the radius of the refined keyframe (0: none).
  double refinement_revisit_radius_meters = 0.0;
  int refinement_revisit_keyframes = 20;
  PointToLineOptions point_to_line;

  bool quiet = false;  // progress bars
};

// Reads options from a YAML mapping (missing keys keep their defaults);
// throws InputError naming `source` for values of the wrong type.
LaserSlamOptions LoadLaserSlamOptions(const YAML::Node& node,
                                      const std::string& source = "config");

}  // namespace stripeslam
