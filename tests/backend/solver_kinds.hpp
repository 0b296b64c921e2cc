#pragma once
// The solvers the shared parameterized test runs. Add a kind here and a case to solve() to
// put another backend (e.g. the incremental smoother) through the same graphs.

#include <string>

#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/gauss_newton.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"

namespace lcl::backend::test {

enum class SolverKind { kGaussNewton, kLevenbergMarquardt, kCeres };

inline std::string nameOf(SolverKind kind) {
  switch (kind) {
    case SolverKind::kGaussNewton:
      return "GaussNewton";
    case SolverKind::kLevenbergMarquardt:
      return "LevenbergMarquardt";
    case SolverKind::kCeres:
      return "Ceres";
  }
  return "Unknown";
}

/// Runs `kind` to a tight optimum.
inline OptimizationResult solve(SolverKind kind, const FactorGraph& graph, const Values& initial) {
  switch (kind) {
    case SolverKind::kGaussNewton: {
      GaussNewtonParams params;
      params.relative_error_tol = 1e-12;
      params.absolute_error_tol = 1e-12;
      return optimizeGaussNewton(graph, initial, params);
    }
    case SolverKind::kLevenbergMarquardt: {
      LevenbergMarquardtParams params;
      params.relative_error_tol = 1e-12;
      params.absolute_error_tol = 1e-12;
      return optimizeLevenbergMarquardt(graph, initial, params);
    }
    case SolverKind::kCeres: {
      CeresParams params;
      params.function_tolerance = 1e-14;
      params.gradient_tolerance = 1e-14;
      params.parameter_tolerance = 1e-12;
      return optimizeCeres(graph, initial, params);
    }
  }
  throw InvalidArgument("unknown solver kind");
}

}  // namespace lcl::backend::test
