# stripeslam_simulation: renders recorded runs (and calibration captures)
# with ground truth, for tests, benchmarks and the sample run.
add_library(stripeslam_simulation STATIC
  board_capture.cc
  renderer.cc
  robot_model.cc
  scene.cc
  simulate_run.cc
  true_calibration.cc
  world.cc
)
target_link_libraries(stripeslam_simulation PUBLIC stripeslam_frontend)
