#pragma once
/// @file conventions.hpp
/// The one tangent convention of lcl, written once. Every pose, Jacobian, covariance and
/// information matrix in the library follows it; converters at foreign boundaries (g2o, Ceres,
/// PCL) translate into it and are round-trip tested.
///
/// - Poses are named `T_a_b`: the transform that maps points from frame b into frame a,
///   `p_a = T_a_b * p_b`. Rotations likewise `R_a_b`.
/// - SE3 tangent vectors are `xi = [omega; v]`: rotation first (rad), then translation (m).
/// - Perturbations are on the right: `T ⊕ xi = T * Exp(xi)`, `y ⊖ x = Log(x^-1 * y)`.
/// - Every Jacobian `J_out_in` is the derivative of `out` with respect to a right perturbation
///   of `in` (or the plain derivative for vectors), in that tangent order.
/// - Covariances and information matrices of poses are over that tangent, in that order.
/// - Units inside: metres and radians. Degrees appear only in printed metrics.
///
/// See docs/conventions.md for the derivations and docs/math/ for each Jacobian.

#include <Eigen/Core>

namespace lcl {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using VectorX = Eigen::VectorXd;
using Matrix3 = Eigen::Matrix3d;
using Matrix4 = Eigen::Matrix4d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;
using MatrixX = Eigen::MatrixXd;

/// Index of the rotation part in an SE3 tangent vector `xi = [omega; v]`.
inline constexpr int kRotationOffset = 0;
/// Index of the translation part in an SE3 tangent vector `xi = [omega; v]`.
inline constexpr int kTranslationOffset = 3;

/// pi, to the precision of a double.
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace lcl
