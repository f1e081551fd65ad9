#include "backend/solver/solver_choice.h"

#include <ceres/types.h>

namespace stripeslam {

std::optional<ceres::LinearSolverType> ParseLinearSolverType(
    const std::string& name) {
  std::string upper;
  for (char c : name) upper += static_cast<char>(std::toupper(c));
  ceres::LinearSolverType type;
  if (!ceres::StringToLinearSolverType(upper, &type)) return std::nullopt;
  return type;
}

ceres::Solver::Options DefaultSolverOptions(int num_threads) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.num_threads = num_threads;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  return options;
}

}  // namespace stripeslam
