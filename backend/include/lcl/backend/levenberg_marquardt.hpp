#pragma once
/// @file levenberg_marquardt.hpp
/// Levenberg-Marquardt over the sparse normal equations: `(J^T J + lambda D) dx = -J^T r`,
/// solved by supernodal CHOLMOD (ordering and symbolic analysis once per solve, numeric
/// factorization per trial). A step is accepted when it lowers the true objective
/// FactorGraph::error; lambda then shrinks by Nielsen's rule from the gain ratio (default) or
/// by `lambda_factor`, and grows after a rejected step (LambdaUpdate).
/// Stopping follows GTSAM: relative or absolute decrease of the error below tolerance.
/// See docs/math/batch_solver.md for the damping matrix D and measured iteration counts.
///
/// Errors as in gauss_newton.hpp; the undamped system is factorized once at the start so that
/// a graph without a prior throws IndeterminantSystem instead of being hidden by the damping.

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/summary.hpp"

namespace lcl::backend {

/// The damping matrix D added as `lambda D`.
enum class Damping {
  kDiagonal,  ///< D = diag(J^T J), each entry clamped to [1e-6, 1e32] (Ceres, Marquardt).
  kIdentity,  ///< D = I (GTSAM's default).
};

/// How lambda changes after a trial step.
enum class LambdaUpdate {
  /// Nielsen (Madsen, Nielsen, Tingleff 2004): after a step with gain ratio rho (actual over
  /// predicted decrease) lambda *= max(1/3, 1 - (2 rho - 1)^3); after a rejected one
  /// lambda *= nu, nu doubling with each rejection in a row (from 2).
  kNielsen,
  /// lambda /= lambda_factor after an accepted step, *= lambda_factor after a rejected one
  /// (GTSAM's default).
  kFixedFactor,
};

struct LevenbergMarquardtParams {
  /// Linearizations allowed.
  int max_iterations = 100;
  /// Stop when (e_old - e_new) / e_old falls below this.
  double relative_error_tol = 1e-5;
  /// Stop when e_old - e_new (or e_new itself) falls below this.
  double absolute_error_tol = 1e-5;
  /// Initial damping, its multiplicative update (LambdaUpdate::kFixedFactor) and its range.
  double lambda_initial = 1e-5;
  double lambda_factor = 10.0;
  double lambda_min = 1e-12;
  double lambda_max = 1e10;
  Damping damping = Damping::kDiagonal;
  LambdaUpdate lambda_update = LambdaUpdate::kNielsen;
  /// Called after every iteration (none when empty).
  IterationCallback on_iteration;
  /// Throws InvalidArgument naming the first parameter out of range.
  void validate() const;
};

OptimizationResult optimizeLevenbergMarquardt(const FactorGraph& graph, const Values& initial,
                                              const LevenbergMarquardtParams& params = {});

}  // namespace lcl::backend
