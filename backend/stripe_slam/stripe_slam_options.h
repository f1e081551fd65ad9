#pragma once

#include "backend/laser_slam/laser_slam_options.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace stripeslam {

// The 2D SLAM core's options for stripe submaps: a submap covers ~0.25 m
// of walking and ~1 m of wall, so grids are finer and windows smaller than
// for a laser log.
LaserSlamOptions SubmapSlamDefaults();

// Options of the joint smoother for stripe runs. Every default is listed by
// `stripeslam config --defaults` and documented in docs/config.md.
struct StripeSmoothingOptions {
  // "refine": the laser plane, camera-mount rotation and ground bias are
  // variables with priors; "fixed": they stay at the nominal values.
  std::string calibration = "refine";
  std::string range_model = "triangulation";  // or "disparity"
  std::string calibration_file;  // stripe-calibration/1 prior override
  std::string motion_file;       // motion.yaml from `calibrate motion`
  std::string table_file;        // table.yaml for the disparity model

  // Front end.
  int column_stride = 8;     // use every n-th detected column
  double min_quality = 0.2;  // detections below are dropped
  double max_range_m = 1.2;  // points farther from the camera dropped
  // Half window of a local quadratic fit that denoises the head joints
  // (time_series_smoothing.h); 0 uses the readings as they are; < 0 (the
  // default, "auto") smooths a body-mounted laser's joints with a window
  // per joint chosen from the readings, and leaves a head laser's alone
  // (docs/config.md says when smoothing helps and when it does not).
  double joint_smoothing_seconds = -1.0;
  // The same for ground0 (body height, pitch, roll); < 0 (the default,
  // "auto") picks each column's window from its readings, whatever the
  // laser's mount: a reading's height noise is metric, so it pulls the
  // run's scale where the point residuals are scale-free (docs/config.md).
  double ground_smoothing_seconds = -1.0;

  // Stage 1 matches submaps of this many seconds of frames, placed inside
  // by short-term odometry; the joint rounds give every keyframe of
  // keyframe_seconds its own pose (0: every frame).
  double submap_seconds = 2.0;
  double keyframe_seconds = 0.2;

  // Before the EM rounds the keyframes enter incremental_step_seconds at a
  // time, the last incremental_window_seconds solved against the past
  // (calibration held); 0 starts the EM rounds from stage 1 directly.
  double incremental_step_seconds = 2.0;
  double incremental_window_seconds = 6.0;

  // EM rounds of re-association and re-solving, and the association radius
  // schedule (linear from start to end).
  int em_iterations = 3;
  double association_radius_start_m = 0.05;
  double association_radius_end_m = 0.03;
  double normal_radius_m = 0.06;         // neighbourhood for a local wall line
  double min_pan_separation_rad = 0.15;  // same-submap pairs need this much
  double model_sigma_m = 0.003;  // floor of every point residual's sigma
  // Floor-hit height sigma beside the pixel noise carried to the height
  // (added in quadrature): the floor's unevenness and the model's error.
  double floor_sigma_m = 0.002;
  // In the joint rounds a point this close to the floor (at the current
  // calibration) is a floor hit; wall points just above the floor fall
  // inside too, always on the high side.
  double floor_height_m = 0.005;
  // Floor hits this many detected columns or fewer from a point above the
  // map's floor band (1.5 cm) in their frame are dropped (floor_hits.h).
  int floor_wall_margin_columns = 8;
  // Floor texture tracked from each frame to the next (floor_features.h):
  // up to this many features a frame pair enter the joint rounds as
  // point-to-point pairs on the floor, a metric measurement of the walk
  // where the walls along the way give none; 0 turns it off. Their sigma
  // is an angle at the camera (pixel noise plus the ground attitude's),
  // carried to the floor.
  int floor_features = 0;
  double floor_feature_sigma_rad = 0.004;
  // Wall texture tracked between frames (wall_features.h): up to this
  // many features a frame pair, each placed on the wall its frame's
  // stripe gives, enter the joint rounds as point-to-point pairs; 0 turns
  // it off. The points are re-placed at each round's calibration
  // and held within it. The sigma is per feature, and a frame pair's
  // features count as one (they share its head-joint readings).
  int wall_features = 20;
  double wall_feature_sigma_m = 0.003;
  // Which frames the wall texture is tracked between: "frames", each
  // frame and the next; "keyframes", each keyframe's anchor frame and the
  // next one's, the keyframe poses alone then carrying the step (a pair
  // inside one keyframe can only move the odometry block, for the whole
  // run).
  std::string wall_feature_pairs = "keyframes";
  double robust_scale = 2.0;  // Cauchy loss scale, in sigmas
  int max_points_per_submap = 1500;

  // Stage 1: the submaps through the 2D SLAM core (sequential matching,
  // verified loop closures, robust pose graph) before the joint problem.
  bool loop_closure = true;
  // true: the output trajectory is the joint rounds' poses; false: the
  // joint rounds only calibrate and stage 1 runs again at that calibration.
  bool joint_trajectory = true;
  double submap_voxel_m = 0.01;  // one matching point per cell
  LaserSlamOptions submap_slam = SubmapSlamDefaults();

  // Priors (1 sigma) around the nominal calibration.
  double prior_plane_tilt_rad = 0.06;  // ~3.4 deg
  double prior_plane_offset_m = 0.005;
  double prior_mount_rotation_rad = 0.02;
  bool refine_mount_translation = false;
  double prior_mount_translation_m = 0.002;
  double prior_ground_height_m = 0.01;
  double prior_ground_angle_rad = 0.03;
  // The calibrated motion model's speed scale, trusted to 3 %: the
  // stripes' shape alone constrains the run's scale only weakly, the
  // walls' texture (wall_features) measures the walk (docs/results.md,
  // sessions 15 and 16).
  double prior_odometry_scale = 0.03;  // relative
  double prior_heading_drift_rad_per_m = 0.05;
  double prior_yaw_gain = 0.05;  // relative error of commanded turn rates
  double prior_lateral_drift_m_per_m = 0.05;  // sideways slip per metre

  int max_solver_iterations = 25;
  int threads = 1;
};

// Reads the `stripe_slam:` section of a config file over the defaults;
// unknown keys are errors (they are typos).
StripeSmoothingOptions LoadStripeSmoothingOptions(const YAML::Node& node,
                                                  const std::string& path);

// The defaults as YAML, for `stripeslam config --defaults`.
std::string StripeSmoothingDefaultsYaml();

}  // namespace stripeslam
