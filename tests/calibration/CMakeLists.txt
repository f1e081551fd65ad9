# Tests of calibration/: known answers on data made in the test.
stripeslam_add_test(NAME calibration_fit_test
  SRCS motion_calibration_test.cc disparity_table_test.cc
  LINK_LIBS stripeslam_calibration)
stripeslam_add_test(NAME camera_calibration_test
  SRCS camera_calibration_test.cc synthetic_board.cc
  LINK_LIBS stripeslam_calibration)
stripeslam_add_test(NAME laser_calibration_test
  SRCS laser_calibration_test.cc synthetic_board.cc
  LINK_LIBS stripeslam_calibration stripeslam_simulation)
stripeslam_add_test(NAME table_capture_test
  SRCS table_capture_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_calibration)
# Photograph-like captures: 1280x720, strong distortion, blur, JPEG.
stripeslam_add_test(NAME photo_capture_test
  SRCS photo_capture_test.cc synthetic_board.cc
  LINK_LIBS stripeslam_calibration)
add_dependencies(table_capture_test stripeslam)
