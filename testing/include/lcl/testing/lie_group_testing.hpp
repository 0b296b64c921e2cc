#pragma once
/// @file lie_group_testing.hpp
/// Generic property checks for the Lie groups of lcl (SO3, SE3), in the spirit of Sophus'
/// test harness: Exp∘Log, Log∘Exp, the Adjoint identity, `Jr Jr^-1 = I`, and every optional
/// Jacobian (Exp, Log, inverse, compose, between, act) against central differences taken
/// through the right perturbation `x ⊕ d = x * Exp(d)`. Each check returns a
/// `::testing::AssertionResult`: `EXPECT_TRUE(checkAdjoint(T, xi, 1e-9))`.
///
/// Tolerances are relative + absolute: an entry passes if `|a - b| <= tol * (1 + |b|)`.
/// Near pi the Log wraps, so the Log Jacobian is differenced with a step below `piMargin(x)`;
/// rotations at exactly pi have no well-defined Log Jacobian check.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "lcl/core/manifold.hpp"
#include "lcl/testing/random_poses.hpp"

namespace lcl {
namespace testing {

template <class G>
using TangentOf = typename Manifold<G>::Tangent;
template <class G>
using JacobianOf = Eigen::Matrix<double, Manifold<G>::kDim, Manifold<G>::kDim>;

namespace detail {

// x ⊕ d and y ⊖ x for groups (right perturbation) and for plain vectors.
inline SO3 plus(const SO3& x, const Vector3& d) { return x.retract(d); }
inline SE3 plus(const SE3& x, const Vector6& d) { return x.retract(d); }
template <int N>
Eigen::Matrix<double, N, 1> plus(const Eigen::Matrix<double, N, 1>& x,
                                 const Eigen::Matrix<double, N, 1>& d) {
  return x + d;
}
inline Vector3 minus(const SO3& y, const SO3& x) { return x.localCoordinates(y); }
inline Vector6 minus(const SE3& y, const SE3& x) { return x.localCoordinates(y); }
template <int N>
Eigen::Matrix<double, N, 1> minus(const Eigen::Matrix<double, N, 1>& y,
                                  const Eigen::Matrix<double, N, 1>& x) {
  return y - x;
}

inline double translationScale(const SO3&) { return 0.0; }
inline double translationScale(const SE3& T) { return T.translation().norm(); }

}  // namespace detail

/// Central difference of `f` at `x`: column i is `(f(x ⊕ h e_i) ⊖ f(x) - f(x ⊕ -h e_i) ⊖ f(x))
/// / 2h`, where ⊕/⊖ are the group operations for SO3/SE3 and +/- for vectors.
template <int InDim, class In, class F>
MatrixX numericalDerivative(const F& f, const In& x, double h) {
  const auto f0 = f(x);
  using Delta = Eigen::Matrix<double, InDim, 1>;
  const int out_dim = static_cast<int>(detail::minus(f0, f0).size());
  MatrixX J(out_dim, InDim);
  for (int i = 0; i < InDim; ++i) {
    const Delta d = h * Delta::Unit(i);
    J.col(i) = (detail::minus(f(detail::plus(x, d)), f0) -
                detail::minus(f(detail::plus(x, Delta(-d))), f0)) /
               (2.0 * h);
  }
  return J;
}

/// Compares two matrices entry by entry with `|a - b| <= tol * (1 + |b|)`; on failure the
/// message names `what`, the largest difference and both matrices.
inline ::testing::AssertionResult matricesNear(const MatrixX& analytic, const MatrixX& numeric,
                                               double tol, const std::string& what) {
  if (analytic.rows() != numeric.rows() || analytic.cols() != numeric.cols()) {
    return ::testing::AssertionFailure()
           << what << ": analytic is " << analytic.rows() << "x" << analytic.cols()
           << ", numerical is " << numeric.rows() << "x" << numeric.cols();
  }
  const MatrixX diff = (analytic - numeric).cwiseAbs();
  const MatrixX allowed =
      tol * (MatrixX::Ones(numeric.rows(), numeric.cols()) + numeric.cwiseAbs());
  if (analytic.allFinite() && ((diff - allowed).array() <= 0.0).all()) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << what << ": max |analytic - numerical| = " << diff.maxCoeff() << " (tol " << tol
         << " relative + absolute)\nanalytic:\n"
         << analytic << "\nnumerical:\n"
         << numeric;
}

/// `y == x` up to `tol` rad of rotation and `tol * (1 + |t|)` m of translation.
template <class G>
::testing::AssertionResult groupsNear(const G& x, const G& y, double tol, const std::string& what) {
  const TangentOf<G> d = x.localCoordinates(y);
  if (d.allFinite() && d.norm() <= tol * (1.0 + detail::translationScale(x))) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << what << ": " << x << " vs " << y
                                       << " (|y ⊖ x| = " << d.norm() << ", tol " << tol << ")";
}

/// `Log(Exp(xi)) == xi`; the rotation angle |omega| must be < pi.
template <class G>
::testing::AssertionResult checkExpLog(const TangentOf<G>& xi, double tol) {
  return matricesNear(G::Exp(xi).Log(), xi, tol, "Log(Exp(xi))");
}

/// `Exp(Log(x)) == x`.
template <class G>
::testing::AssertionResult checkLogExp(const G& x, double tol) {
  return groupsNear(x, G::Exp(x.Log()), tol, "Exp(Log(x))");
}

/// `x Exp(xi) x^-1 == Exp(Ad(x) xi)`.
template <class G>
::testing::AssertionResult checkAdjoint(const G& x, const TangentOf<G>& xi, double tol) {
  return groupsNear(x * G::Exp(xi) * x.inverse(), G::Exp(x.Adjoint() * xi), tol,
                    "x Exp(xi) x^-1 vs Exp(Ad xi)");
}

/// `Jr(xi) Jr^-1(xi) == I`.
template <class G>
::testing::AssertionResult checkRightJacobianInverse(const TangentOf<G>& xi, double tol) {
  const JacobianOf<G> product = G::rightJacobian(xi) * G::rightJacobianInverse(xi);
  return matricesNear(product, JacobianOf<G>::Identity(), tol, "Jr * Jr^-1");
}

/// Every optional Jacobian against central differences of step `h`: Exp at `a.Log()`, Log at
/// `a` (step reduced below piMargin(a)), inverse at `a`, compose and between of (a, b) on both
/// sides, act of `a` on `p` on both arguments.
template <class G>
::testing::AssertionResult checkJacobians(const G& a, const G& b, const Vector3& p, double tol,
                                          double h = 1e-6) {
  constexpr int D = Manifold<G>::kDim;
  using Jac = JacobianOf<G>;
  using ActJac = Eigen::Matrix<double, 3, D>;
  ::testing::AssertionResult result = ::testing::AssertionSuccess();
  const auto check = [&](const MatrixX& analytic, const MatrixX& numeric, const char* what) {
    if (!result) return;
    result = matricesNear(analytic, numeric, tol, what);
  };

  Jac J, J2;
  const TangentOf<G> xi = a.Log();
  G::Exp(xi, &J);
  check(J, numericalDerivative<D>([](const TangentOf<G>& x) { return G::Exp(x); }, xi, h),
        "Exp: J_out_xi");

  const double h_log = std::min(h, 0.25 * piMargin(a));
  a.Log(&J);
  check(J, numericalDerivative<D>([](const G& x) { return x.Log(); }, a, h_log), "Log: J_out_this");

  a.inverse(&J);
  check(J, numericalDerivative<D>([](const G& x) { return x.inverse(); }, a, h),
        "inverse: J_out_this");

  a.compose(b, &J, &J2);
  check(J, numericalDerivative<D>([&](const G& x) { return x.compose(b); }, a, h),
        "compose: J_out_this");
  check(J2, numericalDerivative<D>([&](const G& y) { return a.compose(y); }, b, h),
        "compose: J_out_other");

  a.between(b, &J, &J2);
  check(J, numericalDerivative<D>([&](const G& x) { return x.between(b); }, a, h),
        "between: J_out_this");
  check(J2, numericalDerivative<D>([&](const G& y) { return a.between(y); }, b, h),
        "between: J_out_other");

  ActJac J_act;
  Matrix3 J_p;
  a.act(p, &J_act, &J_p);
  check(J_act, numericalDerivative<D>([&](const G& x) { return x.act(p); }, a, h),
        "act: J_out_this");
  check(J_p, numericalDerivative<3>([&](const Vector3& q) { return a.act(q); }, p, h),
        "act: J_out_p");
  if (!result) result << "\nat a = " << a << ", b = " << b << ", p = " << p.transpose();
  return result;
}

}  // namespace testing
}  // namespace lcl
