#pragma once
/// @file ceres_solver.hpp
/// Solves a FactorGraph with Ceres (a reference for tests and benchmarks). Each pose is a
/// parameter block on a right-perturbation SE3 manifold (`T ⊕ delta = T * Exp(delta)`), each
/// factor a cost function that calls Factor::linearize, so residuals, Jacobians and robust
/// kernels are exactly lcl's. Ceres runs trust-region LM with SPARSE_NORMAL_CHOLESKY
/// (SuiteSparse). Ceres' own cost is half the squared norm, the same scale as FactorGraph::error.
/// Summary.iterations and termination are Ceres' own. Errors as in gauss_newton.hpp.

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/summary.hpp"

namespace lcl::backend {

struct CeresParams {
  int max_iterations = 200;
  /// Ceres' |delta cost| / cost tolerance.
  double function_tolerance = 1e-6;
  /// Ceres' max-norm of the projected gradient tolerance.
  double gradient_tolerance = 1e-10;
  /// Ceres' relative step-size tolerance.
  double parameter_tolerance = 1e-8;
  /// Threads Ceres may use (Jacobian evaluation).
  int num_threads = 1;
  /// Called after every Ceres iteration after its iteration 0 (none when empty).
  IterationCallback on_iteration;
  /// Throws InvalidArgument naming the first parameter out of range.
  void validate() const;
};

OptimizationResult optimizeCeres(const FactorGraph& graph, const Values& initial,
                                 const CeresParams& params = {});

}  // namespace lcl::backend
