#pragma once
/// @file so3.hpp
/// Rotations in 3D, stored as a unit quaternion. Tangent `omega` (rad, axis * angle), right
/// perturbation `R ⊕ omega = R * Exp(omega)`. Every operation takes optional Jacobians
/// `J_out_in` (nullptr = not computed); see docs/math/lie_groups.md for each formula.

#include <Eigen/Geometry>

#include "lcl/core/conventions.hpp"

namespace lcl {

class SO3 {
 public:
  /// The identity rotation.
  SO3() = default;
  /// From a quaternion; it is normalized. Throws NumericalError if it is zero or not finite.
  explicit SO3(const Eigen::Quaterniond& q);
  /// From a rotation matrix; the nearest rotation is taken. Throws NumericalError if not finite.
  static SO3 fromMatrix(const Matrix3& R);

  /// Exponential map; `J_out_omega` is the right Jacobian Jr(omega).
  static SO3 Exp(const Vector3& omega, Matrix3* J_out_omega = nullptr);
  /// Logarithm, angle in [0, pi]; `J_out_this` is Jr^-1(Log(this)). Stable near 0 and pi.
  Vector3 Log(Matrix3* J_out_this = nullptr) const;

  SO3 inverse(Matrix3* J_out_this = nullptr) const;
  /// `this * other`; J_out_this = R_other^T, J_out_other = I.
  SO3 compose(const SO3& other, Matrix3* J_out_this = nullptr,
              Matrix3* J_out_other = nullptr) const;
  /// `this^-1 * other`; J_out_this = -R_other^T R_this, J_out_other = I.
  SO3 between(const SO3& other, Matrix3* J_out_this = nullptr,
              Matrix3* J_out_other = nullptr) const;
  /// Rotates a point: `R * p`; J_out_this = -R [p]x, J_out_p = R.
  Vector3 act(const Vector3& p, Matrix3* J_out_this = nullptr, Matrix3* J_out_p = nullptr) const;

  SO3 operator*(const SO3& other) const { return compose(other); }
  Vector3 operator*(const Vector3& p) const { return act(p); }

  /// `R * Exp(delta)`.
  SO3 retract(const Vector3& delta) const { return compose(Exp(delta)); }
  /// `Log(this^-1 * other)`, so that `retract(localCoordinates(other)) == other`.
  Vector3 localCoordinates(const SO3& other) const { return between(other).Log(); }

  /// Adjoint: `R Exp(w) R^-1 = Exp(Ad w)`, which for SO3 is R itself.
  Matrix3 Adjoint() const { return matrix(); }
  Matrix3 matrix() const { return q_.toRotationMatrix(); }
  const Eigen::Quaterniond& quaternion() const { return q_; }
  /// Rotation angle in [0, pi] (rad).
  double angle() const;

  /// Skew-symmetric matrix: `hat(a) * b == a.cross(b)`.
  static Matrix3 hat(const Vector3& a);
  static Vector3 vee(const Matrix3& A);
  /// Right Jacobian: `Exp(w + d) ≈ Exp(w) Exp(Jr(w) d)`.
  static Matrix3 rightJacobian(const Vector3& omega);
  static Matrix3 rightJacobianInverse(const Vector3& omega);
  /// Left Jacobian: `Exp(w + d) ≈ Exp(Jl(w) d) Exp(w)`; Jl(w) = Jr(-w) = Jr(w)^T.
  static Matrix3 leftJacobian(const Vector3& omega) { return rightJacobian(-omega); }
  static Matrix3 leftJacobianInverse(const Vector3& omega) { return rightJacobianInverse(-omega); }

  bool isApprox(const SO3& other, double tol = 1e-9) const;

 private:
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
};

}  // namespace lcl
