# stripeslam_frontend: geometry core, input readers, stripe detection, range
# models and odometry: everything that turns raw input into measurements.
add_library(stripeslam_frontend STATIC
  geometry/kinematic_chain.cc
  geometry/laser_plane.cc
  geometry/pinhole_camera.cc
  io/atomic_file.cc
  io/calibration_file.cc
  io/carmen_log.cc
  io/csv_reader.cc
  io/pose_graph_file.cc
  io/recorded_run.cc
  io/time_series.cc
  io/unit_checks.cc
  io/time_series_smoothing.cc
  odometry/floor_features.cc
  odometry/lucas_kanade.cc
  odometry/motion_model.cc
  odometry/odometry_motion_model.cc
  odometry/planar_consensus.cc
  odometry/walk_motion_model.cc
  odometry/wall_features.cc
  range/disparity_range_model.cc
  range/horizon.cc
  range/range_model.cc
  range/triangulation_range_model.cc
  stripe/hough_stripe_extractor.cc
  stripe/stripe_detector.cc
  stripe/stripe_scan.cc
  util/progress.cc
  util/significant_digits.cc
)
target_link_libraries(stripeslam_frontend PUBLIC
  Ceres::ceres Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp ZLIB::ZLIB BZip2::BZip2
  nlohmann_json::nlohmann_json)
target_include_directories(stripeslam_frontend PUBLIC ${OpenCV_INCLUDE_DIRS})
