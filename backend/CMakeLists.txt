# stripeslam_backend: the Ceres problems (pose graph, joint smoothing), scan
# matching and loop closure, and the occupancy maps built from the result.
add_library(stripeslam_backend STATIC
  solver/solver_choice.cc
)
target_link_libraries(stripeslam_backend PUBLIC stripeslam_frontend)
