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
/// `factorLinearizationNear` checks `linearize()` itself (whitening, robust kernel scale, and
/// the loss gradient) the same way.
///
/// This header also brings in random_poses.hpp (seeded poses, the hard-pose list) and
/// lie_group_testing.hpp (generic SO3/SE3 property checks).
/// Note: the namespace is `lcl::testing`; inside `using namespace lcl;` write `::testing::`
/// for GoogleTest's own namespace.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcl/core/factor.hpp"
#include "lcl/testing/lie_group_testing.hpp"
#include "lcl/testing/random_poses.hpp"

namespace lcl {
namespace testing {

/// Central-difference Jacobians of `factor.unwhitenedError` at `values`, one block per key in
/// key order (`dim() x tangentDim(key)`), each key perturbed by `retract(value, ±h e_i)`.
/// Central differences of the vector `f(values)` with respect to `key`, perturbed by
/// `retract(value, ±h e_i)`: one column per tangent entry.
template <class F>
MatrixX centralDifferences(const Values& values, Key key, double h, F&& f) {
  const Value& x = values.valueAt(key);
  const int n = tangentDim(x);
  Values perturbed = values;
  MatrixX J;
  for (int i = 0; i < n; ++i) {
    const VectorX d = h * VectorX::Unit(n, i);
    perturbed.update(key, retract(x, d));
    const VectorX plus = f(perturbed);
    perturbed.update(key, retract(x, -d));
    const VectorX minus = f(perturbed);
    if (i == 0) J.resize(plus.size(), n);
    J.col(i) = (plus - minus) / (2.0 * h);
  }
  return J;
}

inline std::vector<MatrixX> numericalJacobians(const NoiseModelFactor& factor, const Values& values,
                                               double h = 1e-6) {
  std::vector<MatrixX> jacobians;
  for (const Key key : factor.keys()) {
    jacobians.push_back(centralDifferences(
        values, key, h, [&factor](const Values& v) { return factor.unwhitenedError(v); }));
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

/// Checks what the optimizers use, `factor.linearize(values)`, against the factor's own
/// residual and numerical differences, with its noise model and kernel: the residual is
/// `s R r` and each Jacobian block `s R J` (R the square-root information, s the kernel's IRLS
/// scale at `||R r||`, J central differences of the unwhitened residual), and `J^T r` of the
/// linearization is the gradient of `factor.error` (central differences of the loss itself,
/// so a whitening order or kernel-weight bug shows even where J is right).
inline ::testing::AssertionResult factorLinearizationNear(const NoiseModelFactor& factor,
                                                          const Values& values, double tol,
                                                          double h = 1e-6) {
  LinearizedFactor linearized;
  factor.linearize(values, linearized);
  const MatrixX& R = factor.noiseModel().sqrtInformation();
  const VectorX r_white = R * factor.unwhitenedError(values);
  const double s = factor.noiseModel().robustScale(r_white.norm());
  ::testing::AssertionResult result =
      matricesNear(linearized.residual, s * r_white, tol, "whitened residual");
  if (!result) return result;
  if (linearized.jacobians.size() != factor.keys().size()) {
    return ::testing::AssertionFailure() << linearized.jacobians.size() << " Jacobian blocks for "
                                         << factor.keys().size() << " keys";
  }
  const std::vector<MatrixX> numeric = numericalJacobians(factor, values, h);
  for (std::size_t k = 0; k < numeric.size(); ++k) {
    const Key key = factor.keys()[k];
    result = matricesNear(linearized.jacobians[k], s * R * numeric[k], tol,
                          "whitened Jacobian w.r.t. " + key.toString());
    if (!result) return result;
    const VectorX gradient = centralDifferences(values, key, h, [&factor](const Values& v) {
                               return VectorX::Constant(1, factor.error(v));
                             }).transpose();
    const int n = static_cast<int>(gradient.size());
    // The rounding error of a central difference of the loss grows with the loss itself.
    const VectorX linearized_gradient = linearized.jacobians[k].transpose() * linearized.residual;
    const double rounding = 1e-14 * std::abs(factor.error(values)) / h;
    for (int i = 0; i < n; ++i) {
      const double difference = std::abs(linearized_gradient(i) - gradient(i));
      if (difference > tol * (1.0 + std::abs(gradient(i))) + rounding) {
        return ::testing::AssertionFailure()
               << "gradient J^T r of the loss w.r.t. " << key.toString() << ", entry " << i
               << ": linearization " << linearized_gradient(i) << ", numerical " << gradient(i)
               << " (rounding allowance " << rounding << ")";
      }
    }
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
