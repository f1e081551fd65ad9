stripeslam_add_test(NAME geometry_test
  SRCS geometry/se2_test.cc geometry/lift_test.cc geometry/kinematic_chain_test.cc
       geometry/pinhole_camera_test.cc geometry/laser_plane_test.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME util_test
  SRCS util/median_test.cc util/significant_digits_test.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME recorded_run_test
  SRCS io/recorded_run_test.cc io/csv_reader_test.cc
       io/time_series_smoothing_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME carmen_log_test
  SRCS io/carmen_log_test.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME range_model_test
  SRCS range/stripe_geometry_test.cc range/range_model_test.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME stripe_detector_test
  SRCS stripe/stripe_detector_test.cc stripe/synthetic_stripe.cc
       stripe/hough_stripe_extractor_test.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME pose_graph_file_test
  SRCS io/pose_graph_file_test.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME calibration_file_test
  SRCS io/calibration_file_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME motion_model_test
  SRCS odometry/motion_model_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_frontend)
stripeslam_add_test(NAME floor_features_test
  SRCS odometry/floor_features_test.cc odometry/lucas_kanade_test.cc
       odometry/wall_features_test.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_simulation stripeslam_frontend)
stripeslam_add_test(NAME stripe_simulation_test
  SRCS stripe/stripe_simulation_test.cc stripe/simulated_stripe_truth.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_simulation stripeslam_frontend)
stripeslam_add_benchmark(NAME stripe_benchmark
  SRCS stripe_benchmark.cc stripe/simulated_stripe_truth.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_simulation stripeslam_frontend)
