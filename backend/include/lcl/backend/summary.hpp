#pragma once
/// @file summary.hpp
/// What a batch solve reports: how it ended, how many iterations it took, the objective
/// (FactorGraph::error) before and after, and the wall time of the solve itself.

#include <functional>
#include <string>

#include "lcl/core/values.hpp"

namespace lcl::backend {

/// Why an optimizer stopped.
enum class Termination {
  kConverged,      ///< The relative or absolute decrease of the error fell below tolerance.
  kMaxIterations,  ///< The iteration budget ran out first.
  kNoDecrease,     ///< No step decreased the error (LM: damping reached its maximum).
  kFailed,         ///< The solver failed (message says why).
};

/// "converged", "max_iterations", "no_decrease" or "failed".
const char* toString(Termination termination);

struct Summary {
  /// Linearizations (GN/LM) or solver iterations (Ceres) performed.
  int iterations = 0;
  /// Objective at the initial values and at the returned values.
  double initial_error = 0.0;
  double final_error = 0.0;
  Termination termination = Termination::kFailed;
  /// Human-readable detail on the termination.
  std::string message;
  /// Wall time of the solve only (s), excluding the caller's graph construction.
  double solve_time_s = 0.0;
};

/// What a batch solver tells its `on_iteration` callback after each iteration: progress output
/// for long solves (`lcl optimize` prints it on stderr).
struct IterationProgress {
  int iteration = 0;       ///< 1-based: linearizations (GN/LM) or Ceres iterations so far
  double error = 0.0;      ///< objective at the values the iteration ended with
  double elapsed_s = 0.0;  ///< wall time since the solve started
};

/// Called by the solver's thread after every iteration; an exception it throws ends the solve
/// and passes to the caller.
using IterationCallback = std::function<void(const IterationProgress&)>;

struct OptimizationResult {
  /// The optimized values: every key of the initial values.
  Values values;
  Summary summary;
};

}  // namespace lcl::backend
