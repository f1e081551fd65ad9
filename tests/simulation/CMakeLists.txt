stripeslam_add_test(NAME simulation_test
  SRCS simulate_run_test.cc scene_test.cc board_capture_test.cc
       ../support/sample_run.cc
  LINK_LIBS stripeslam_simulation)
stripeslam_add_benchmark(NAME simulation_benchmark
  SRCS simulation_benchmark.cc
  LINK_LIBS stripeslam_simulation)
