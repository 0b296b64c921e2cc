#pragma once
/// @file factor_testing.hpp
/// Public test helpers for factor authors (GoogleTest):
///
///   EXPECT_FACTOR_JACOBIANS_NEAR(factor, values, 1e-6);
///
/// compares the analytic Jacobians of `factor.unwhitenedError(values, &J)` with central
/// differences of the same residual, each variable perturbed through `lcl::retract` (the right
/// perturbation of conventions.hpp), so a Jacobian that is right only at zero error fails.
/// On failure it prints the key, the largest difference and both matrices.
///
/// Tolerance: an entry passes if `|analytic - numerical| <= tol * (1 + |numerical|)`. With the
/// default step h = 1e-6 the rounding error of a central difference is about 1e-16 * |r| / h,
/// so tol = 1e-6 suits residuals up to a few hundred metres.
/// Near pi a Log-based residual wraps: if a residual's rotation angle is within h of pi the
/// numerical Jacobian is meaningless; use `factorJacobiansNear(..., h)` with h < pi - angle.
///
/// This header also brings in random_poses.hpp (seeded poses, the hard-pose list) and
/// lie_group_testing.hpp (generic SO3/SE3 property checks).
/// Note: the namespace is `lcl::testing`; inside `using namespace lcl;` write `::testing::`
/// for GoogleTest's own namespace.

#include <gtest/gtest.h>

#include <vector>

#include "lcl/core/factor.hpp"
#include "lcl/testing/lie_group_testing.hpp"
#include "lcl/testing/random_poses.hpp"

namespace lcl {
namespace testing {

/// Central-difference Jacobians of `factor.unwhitenedError` at `values`, one block per key in
/// key order (`dim() x tangentDim(key)`), each key perturbed by `retract(value, ±h e_i)`.
inline std::vector<MatrixX> numericalJacobians(const NoiseModelFactor& factor, const Values& values,
                                               double h = 1e-6) {
  std::vector<MatrixX> jacobians;
  for (const Key key : factor.keys()) {
    const Value& x = values.valueAt(key);
    const int n = tangentDim(x);
    MatrixX J(factor.dim(), n);
    Values perturbed = values;
    for (int i = 0; i < n; ++i) {
      const VectorX d = h * VectorX::Unit(n, i);
      perturbed.update(key, retract(x, d));
      const VectorX r_plus = factor.unwhitenedError(perturbed);
      perturbed.update(key, retract(x, -d));
      const VectorX r_minus = factor.unwhitenedError(perturbed);
      J.col(i) = (r_plus - r_minus) / (2.0 * h);
    }
    jacobians.push_back(std::move(J));
  }
  return jacobians;
}

/// The check behind EXPECT_FACTOR_JACOBIANS_NEAR, callable with an explicit step `h`.
inline ::testing::AssertionResult factorJacobiansNear(const NoiseModelFactor& factor,
                                                      const Values& values, double tol,
                                                      double h = 1e-6) {
  std::vector<MatrixX> analytic;
  const VectorX r = factor.unwhitenedError(values, &analytic);
  if (r.size() != factor.dim()) {
    return ::testing::AssertionFailure()
           << "residual has " << r.size() << " entries, factor dim() is " << factor.dim();
  }
  if (analytic.size() != factor.keys().size()) {
    return ::testing::AssertionFailure()
           << analytic.size() << " Jacobian blocks for " << factor.keys().size() << " keys";
  }
  const std::vector<MatrixX> numeric = numericalJacobians(factor, values, h);
  for (std::size_t k = 0; k < analytic.size(); ++k) {
    const std::string what = "Jacobian w.r.t. " + factor.keys()[k].toString();
    ::testing::AssertionResult result = matricesNear(analytic[k], numeric[k], tol, what);
    if (!result) return result << "\nresidual: " << r.transpose();
  }
  return ::testing::AssertionSuccess();
}

/// Predicate-formatter form for EXPECT_PRED_FORMAT3.
inline ::testing::AssertionResult factorJacobiansNearFormat(const char* factor_expr,
                                                            const char* values_expr,
                                                            const char* /*tol_expr*/,
                                                            const NoiseModelFactor& factor,
                                                            const Values& values, double tol) {
  ::testing::AssertionResult result = factorJacobiansNear(factor, values, tol);
  if (result) return result;
  return ::testing::AssertionFailure()
         << factor_expr << " at " << values_expr << ": " << result.message();
}

}  // namespace testing
}  // namespace lcl

/// Expects the analytic Jacobians of `factor` (a NoiseModelFactor) at `values` to match
/// central differences within `tol` (relative + absolute, see the file comment).
#define EXPECT_FACTOR_JACOBIANS_NEAR(factor, values, tol) \
  EXPECT_PRED_FORMAT3(::lcl::testing::factorJacobiansNearFormat, factor, values, tol)
/// As EXPECT_FACTOR_JACOBIANS_NEAR, but fatal.
#define ASSERT_FACTOR_JACOBIANS_NEAR(factor, values, tol) \
  ASSERT_PRED_FORMAT3(::lcl::testing::factorJacobiansNearFormat, factor, values, tol)
