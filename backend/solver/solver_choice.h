#pragma once

#include <ceres/solver.h>

#include <optional>
#include <string>

namespace stripeslam {

// Parses a Ceres linear solver name as the command line and the YAML config
// spell it ("sparse_normal_cholesky", "dense_qr", "sparse_schur",
// "dense_normal_cholesky", "dense_schur", "iterative_schur", "cgnr").
std::optional<ceres::LinearSolverType> ParseLinearSolverType(
    const std::string& name);

// Solver options shared by every problem of the back end: sparse normal
// Cholesky on SuiteSparse unless told otherwise, deterministic (one thread
// unless `num_threads` says more), quiet.
ceres::Solver::Options DefaultSolverOptions(int num_threads = 1);

}  // namespace stripeslam
