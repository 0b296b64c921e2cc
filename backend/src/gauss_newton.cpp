#include "lcl/backend/gauss_newton.hpp"

#include <cmath>
#include <utility>

#include "normal_equations.hpp"
#include "solver_support.hpp"
#include "sparse_cholesky.hpp"

namespace lcl::backend {

OptimizationResult optimizeGaussNewton(const FactorGraph& graph, const Values& initial,
                                       const GaussNewtonParams& params) {
  params.validate();
  const internal::Stopwatch stopwatch;
  internal::CholmodCommon common;
  internal::NormalEquations system(graph, initial, common);
  OptimizationResult result;
  if (!internal::startSolve(graph, initial, system, result)) return result;
  Summary& summary = result.summary;
  double error = summary.initial_error;

  internal::SparseCholesky cholesky(common);
  cholesky.analyze(system.hessian());
  Values candidate = initial;
  VectorX rhs, dx;
  summary.termination = Termination::kMaxIterations;
  summary.message = "reached max_iterations";
  while (summary.iterations < params.max_iterations) {
    // 1. Linearize and factorize the undamped normal equations.
    system.linearize(result.values);
    const int failed_column = cholesky.factorize(system.hessian());
    if (failed_column >= 0) internal::throwIndeterminant(system, failed_column);
    // 2. Solve H dx = -g and take the full step.
    rhs = -system.gradient();
    cholesky.solve(rhs, dx);
    system.retract(result.values, dx, candidate);
    const double new_error = graph.error(candidate);
    ++summary.iterations;
    // 3. Stop on convergence; an increase, or a step to where a factor is not finite, keeps
    //    the previous values.
    if (!(new_error <= error)) {
      summary.termination = Termination::kNoDecrease;
      summary.message = std::isfinite(new_error)
                            ? "the Gauss-Newton step increased the error"
                            : "the Gauss-Newton step reached values where a factor's error is "
                              "not finite";
      internal::reportIteration(params.on_iteration, summary.iterations, error, stopwatch);
      break;
    }
    std::swap(result.values, candidate);
    const bool converged = internal::hasConverged(error, new_error, params.relative_error_tol,
                                                  params.absolute_error_tol);
    error = new_error;
    internal::reportIteration(params.on_iteration, summary.iterations, error, stopwatch);
    if (converged) {
      summary.termination = Termination::kConverged;
      summary.message = "error decrease below tolerance";
      break;
    }
  }
  summary.final_error = error;
  summary.solve_time_s = stopwatch.seconds();
  return result;
}

}  // namespace lcl::backend
