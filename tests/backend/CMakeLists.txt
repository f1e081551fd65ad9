# Back-end tests and benchmarks.
stripeslam_add_test(NAME scan_matching_test
  SRCS scan_matching/scan_matcher_test.cc
       scan_matching/point_to_line_matcher_test.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME map_test
  SRCS map/occupancy_grid_test.cc map/map_reader_test.cc
       map/stripe_map_points_test.cc map/room_scans.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME map_simulated_run_test
  SRCS map/simulated_run_map_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_backend stripeslam_simulation)
stripeslam_add_test(NAME output_test
  SRCS output/output_writer_test.cc output/export_command_test.cc
       map/room_scans.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME html_report_test
  SRCS report/html_report_test.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME posegraph_test
  SRCS posegraph/pose_graph_optimizer_test.cc posegraph/synthetic_pose_graph.cc
       posegraph/loop_closure_consistency_test.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME posegraph_dataset_test
  SRCS posegraph/pose_graph_dataset_test.cc posegraph/synthetic_pose_graph.cc
       posegraph/robust_dataset_check.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME posegraph_robust_manhattan20_test
  SRCS posegraph/robust_manhattan_20_test.cc posegraph/synthetic_pose_graph.cc
       posegraph/robust_dataset_check.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME posegraph_robust_manhattan50_test
  SRCS posegraph/robust_manhattan_50_test.cc posegraph/synthetic_pose_graph.cc
       posegraph/robust_dataset_check.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_benchmark(NAME posegraph_benchmark
  SRCS posegraph_benchmark.cc posegraph/synthetic_pose_graph.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_benchmark(NAME map_benchmark
  SRCS map_benchmark.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME laser_slam_test
  SRCS laser_slam/laser_slam_test.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_test(NAME evaluation_test
  SRCS evaluation/evaluation_test.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_benchmark(NAME laser_slam_benchmark
  SRCS laser_slam_benchmark.cc
  LINK_LIBS stripeslam_backend)
stripeslam_add_benchmark(NAME stripe_slam_benchmark
  SRCS stripe_slam_benchmark.cc
  LINK_LIBS stripeslam_backend stripeslam_simulation)
stripeslam_add_test(NAME stripe_slam_test
  SRCS stripe_slam/stripe_residuals_test.cc stripe_slam/stripe_smoother_test.cc
       stripe_slam/floor_hits_test.cc stripe_slam/step_alignment_test.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_backend stripeslam_simulation)
