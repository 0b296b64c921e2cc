#pragma once
// The solvers the shared parameterized test runs: the batch solvers, Ceres and the incremental
// smoother (replayed one vertex at a time, then relinearized as a whole until it settles).

#include <string>

#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/gauss_newton.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"

namespace lcl::backend::test {

enum class SolverKind { kGaussNewton, kLevenbergMarquardt, kCeres, kIncremental };

inline std::string nameOf(SolverKind kind) {
  switch (kind) {
    case SolverKind::kGaussNewton:
      return "GaussNewton";
    case SolverKind::kLevenbergMarquardt:
      return "LevenbergMarquardt";
    case SolverKind::kCeres:
      return "Ceres";
    case SolverKind::kIncremental:
      return "IncrementalSmoother";
  }
  return "Unknown";
}

/// The smoother fed as a replay (replayIncrementally: vertices in key order, each with the
/// factors whose keys are all known by then), then relinearized as a whole until the estimate
/// stops moving.
inline OptimizationResult solveIncrementally(const FactorGraph& graph, const Values& initial) {
  IncrementalSmootherParams params;
  params.relinearize_threshold = 1e-9;
  params.wildfire_threshold = 0.0;
  const ReplayResult replay = replayIncrementally(graph.factors(), initial, {}, params, 50);
  OptimizationResult result{replay.values, {}};
  result.summary.iterations = static_cast<int>(replay.update_ms.size()) + replay.settle_updates;
  result.summary.initial_error = graph.error(initial);
  result.summary.final_error = graph.error(result.values);
  result.summary.termination =
      replay.settled ? Termination::kConverged : Termination::kMaxIterations;
  result.summary.solve_time_s = replay.total_time_s;
  return result;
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
    case SolverKind::kIncremental:
      return solveIncrementally(graph, initial);
  }
  throw InvalidArgument("unknown solver kind");
}

}  // namespace lcl::backend::test
