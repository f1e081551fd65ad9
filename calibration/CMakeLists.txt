# stripeslam_calibration: the `calibrate` tools: camera intrinsics from
# board images, the laser plane from boards crossed by the stripe, the
# thesis's disparity table as a physical curve, and the walk motion model
# from the thesis's trial end points.
add_library(stripeslam_calibration STATIC
  board_target.cc
  camera_calibration.cc
  disparity_table.cc
  disparity_table_fit.cc
  motion_calibration.cc
  image_folder.cc
  laser_calibration.cc
  laser_refinement.cc
  plane_fit.cc
  sensor_yaml.cc
  stripe_clearance.cc
  stripe_pixels.cc
  table_capture.cc
)
target_link_libraries(stripeslam_calibration PUBLIC stripeslam_backend)
