#pragma once
// Private helpers shared by the batch solvers.

#include <chrono>

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/summary.hpp"
#include "normal_equations.hpp"

namespace lcl::backend::internal {

/// FactorGraph::error, but throws NumericalError naming the factor whose error is not finite.
double checkedError(const FactorGraph& graph, const Values& values);

/// Throws IndeterminantSystem naming the variable of scalar column `column`, with the hint.
[[noreturn]] void throwIndeterminant(const NormalEquations& system, int column);

/// GTSAM's test: converged when the error, its absolute decrease or its relative decrease
/// fall below tolerance. `new_error > old_error` never counts as converged.
bool hasConverged(double old_error, double new_error, double relative_tol, double absolute_tol);

/// Starts `result` at `initial` with the summary's initial and final error set; returns false,
/// with the summary marked converged, when `system` has no variables and nothing is to solve.
bool startSolve(const FactorGraph& graph, const Values& initial, const NormalEquations& system,
                OptimizationResult& result);

/// Wall-clock seconds since construction.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// Calls `on_iteration` (if set) with the iteration just ended.
inline void reportIteration(const IterationCallback& on_iteration, int iteration, double error,
                            const Stopwatch& stopwatch) {
  if (on_iteration) on_iteration(IterationProgress{iteration, error, stopwatch.seconds()});
}

}  // namespace lcl::backend::internal
