#include "lcl/backend/levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "normal_equations.hpp"
#include "solver_support.hpp"
#include "sparse_cholesky.hpp"

namespace lcl::backend {

OptimizationResult optimizeLevenbergMarquardt(const FactorGraph& graph, const Values& initial,
                                              const LevenbergMarquardtParams& params) {
  params.validate();
  const internal::Stopwatch stopwatch;
  internal::CholmodCommon common;
  internal::NormalEquations system(graph, initial, common);
  OptimizationResult result;
  if (!internal::startSolve(graph, initial, system, result)) return result;
  Summary& summary = result.summary;
  double error = summary.initial_error;

  // 1. Symbolic analysis once; the undamped system must be positive definite (else damping
  //    would hide a missing prior).
  internal::SparseCholesky cholesky(common);
  cholesky.analyze(system.hessian());
  system.linearize(result.values);
  const int failed_column = cholesky.factorize(system.hessian());
  if (failed_column >= 0) internal::throwIndeterminant(system, failed_column);

  int factorizations = 1;
  const bool diagonal = params.damping == Damping::kDiagonal;
  double lambda = params.lambda_initial;
  const bool nielsen = params.lambda_update == LambdaUpdate::kNielsen;
  double nu = 2.0;  // Nielsen's growth factor after consecutive rejections
  Values candidate = initial;
  VectorX rhs, dx;
  summary.termination = Termination::kMaxIterations;
  summary.message = "reached max_iterations";
  while (summary.iterations < params.max_iterations) {
    if (summary.iterations > 0) system.linearize(result.values);
    rhs = -system.gradient();
    ++summary.iterations;
    // 2. Raise lambda until a step lowers the true objective. The first trial of the first
    //    iteration is the Gauss-Newton step of the check factorization (lambda = 0).
    double new_error = error;
    bool accepted = false;
    bool at_minimum = false;
    bool undamped_trial = summary.iterations == 1;
    bool first_trial = true;
    while (!accepted) {
      if (!undamped_trial) {
        system.damp(lambda, diagonal);
        ++factorizations;
      }
      if (undamped_trial || cholesky.factorize(system.hessian()) < 0) {
        cholesky.solve(rhs, dx);
        system.retract(result.values, dx, candidate);
        // A trial point where some factor is not finite is a rejected step, as a worse one:
        // the damping grows and the step shrinks back towards where every factor is defined.
        new_error = graph.error(candidate);
        accepted = new_error < error;  // false for NaN and infinity
        // The first step of the iteration that could be tried failed, with little damping, and
        // the quadratic model predicts it no more decrease than the tolerances: the error is at
        // its minimum up to rounding.
        if (!accepted && first_trial && (undamped_trial || lambda <= params.lambda_initial)) {
          const double predicted = system.modelDecrease(dx);
          at_minimum = predicted <= params.absolute_error_tol ||
                       predicted <= params.relative_error_tol * error;
        }
        first_trial = false;
      }
      if (at_minimum) break;
      if (undamped_trial) {
        undamped_trial = false;
      } else if (accepted) {
        double shrink = 1.0 / params.lambda_factor;
        if (nielsen) {
          // A model that predicts no decrease says nothing about the step: keep lambda.
          const double predicted = system.modelDecrease(dx);
          const double rho = (error - new_error) / predicted;
          shrink = predicted > 0.0 ? std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)) : 1.0;
          nu = 2.0;
        }
        lambda = std::clamp(lambda * shrink, params.lambda_min, params.lambda_max);
      } else if (lambda >= params.lambda_max) {
        break;
      } else {
        lambda = std::min(lambda * (nielsen ? nu : params.lambda_factor), params.lambda_max);
        if (nielsen) nu *= 2.0;
      }
    }
    if (at_minimum) {
      summary.termination = Termination::kConverged;
      summary.message = "predicted error decrease below tolerance";
      internal::reportIteration(params.on_iteration, summary.iterations, error, stopwatch);
      break;
    }
    if (!accepted) {
      summary.termination = Termination::kNoDecrease;
      summary.message = "no step decreased the error up to lambda_max";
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
  summary.message += " (" + std::to_string(factorizations) + " factorizations)";
  summary.solve_time_s = stopwatch.seconds();
  return result;
}

}  // namespace lcl::backend
