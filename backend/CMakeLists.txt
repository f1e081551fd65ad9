# stripeslam_backend: the Ceres problems (pose graph, joint smoothing), scan
# matching and loop closure, and the occupancy maps built from the result.
add_library(stripeslam_backend STATIC
  solver/solver_choice.cc
  posegraph/gnc_weights.cc
  posegraph/loop_closure_consistency.cc
  posegraph/pose_graph_initialization.cc
  posegraph/pose_graph_optimizer.cc
  posegraph/pose_graph_summary.cc
  scan_matching/ceres_scan_matcher.cc
  scan_matching/correlative_scan_matcher.cc
  scan_matching/likelihood_grid.cc
  scan_matching/point_to_line_matcher.cc
  scan_matching/scan_matcher.cc
  laser_slam/carmen_pipeline.cc
  laser_slam/carmen_summary.cc
  laser_slam/scan_slam.cc
  laser_slam/laser_pose_graph.cc
  laser_slam/laser_slam_options.cc
  laser_slam/loop_closure.cc
  evaluation/groundtruth_metric.cc
  evaluation/relation_metric.cc
  evaluation/trajectory_lookup.cc
  map/map_reader.cc
  map/occupancy_grid.cc
  map/stripe_map_points.cc
  output/map_files.cc
  output/output_options_yaml.cc
  output/output_writer.cc
  output/point_cloud_file.cc
  output/saved_result.cc
  output/text_format.cc
  output/trajectory_files.cc
  report/html_report.cc
  stripe_slam/floor_hits.cc
  stripe_slam/linearized_point.cc
  stripe_slam/point_associations.cc
  stripe_slam/stripe_slam_options.cc
  stripe_slam/step_alignment.cc
  stripe_slam/stripe_smoother.cc
)
target_link_libraries(stripeslam_backend PUBLIC stripeslam_frontend)
