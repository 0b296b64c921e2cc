#pragma once
/// @file gauss_newton.hpp
/// Undamped Gauss-Newton over the sparse normal equations `(J^T J) dx = -J^T r`, solved by a
/// supernodal CHOLMOD Cholesky factorization (fill-reducing ordering computed once per solve).
/// Each iteration relinearizes every factor and retracts every variable: `x <- x ⊕ dx`.
///
/// Throws KeyNotFound if a factor's key is missing from `initial`, IndeterminantSystem if a
/// variable of `initial` is touched by no factor or the system is singular (the message names
/// the variable, e.g. a graph without a prior), NumericalError if a residual is not finite.

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/summary.hpp"

namespace lcl::backend {

struct GaussNewtonParams {
  /// Linearizations allowed.
  int max_iterations = 100;
  /// Stop when (e_old - e_new) / e_old falls below this.
  double relative_error_tol = 1e-5;
  /// Stop when e_old - e_new (or e_new itself) falls below this.
  double absolute_error_tol = 1e-5;
  /// Called after every iteration (none when empty).
  IterationCallback on_iteration;
  /// Throws InvalidArgument unless max_iterations > 0 and both tolerances are >= 0 and finite.
  void validate() const;
};

OptimizationResult optimizeGaussNewton(const FactorGraph& graph, const Values& initial,
                                       const GaussNewtonParams& params = {});

}  // namespace lcl::backend
