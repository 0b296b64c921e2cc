#pragma once
/// @file se3.hpp
/// Rigid transforms `T_a_b = (R_a_b, t_a_b)`, `p_a = R p_b + t`. Tangent `xi = [omega; v]`,
/// right perturbation `T ⊕ xi = T * Exp(xi)`. Exp and Log are the true SE3 maps (not the
/// SO3 x R3 product), the same as GTSAM's Pose3 Expmap/Logmap. Optional Jacobians `J_out_in`
/// as in so3.hpp; formulas in docs/math/lie_groups.md.

#include <ostream>

#include "lcl/core/so3.hpp"

namespace lcl {

class SE3 {
 public:
  /// The identity transform.
  SE3() = default;
  SE3(const SO3& R, const Vector3& t) : R_(R), t_(t) {}
  SE3(const Eigen::Quaterniond& q, const Vector3& t) : R_(q), t_(t) {}
  /// From a 4x4 (or the top 3x4 of a) homogeneous matrix; the rotation is projected onto SO3.
  static SE3 fromMatrix(const Matrix4& T);

  /// Exponential map; `J_out_xi` is the SE3 right Jacobian Jr(xi).
  static SE3 Exp(const Vector6& xi, Matrix6* J_out_xi = nullptr);
  /// Logarithm; `J_out_this` is Jr^-1(Log(this)). Stable near 0 and near a rotation of pi.
  Vector6 Log(Matrix6* J_out_this = nullptr) const;

  /// J_out_this = -Ad(this).
  SE3 inverse(Matrix6* J_out_this = nullptr) const;
  /// `this * other`; J_out_this = Ad(other^-1), J_out_other = I.
  SE3 compose(const SE3& other, Matrix6* J_out_this = nullptr,
              Matrix6* J_out_other = nullptr) const;
  /// `this^-1 * other`; J_out_this = -Ad(other^-1 * this), J_out_other = I.
  SE3 between(const SE3& other, Matrix6* J_out_this = nullptr,
              Matrix6* J_out_other = nullptr) const;
  /// Transforms a point: `R p + t`; J_out_this = [-R [p]x, R], J_out_p = R.
  Vector3 act(const Vector3& p, Matrix36* J_out_this = nullptr, Matrix3* J_out_p = nullptr) const;

  SE3 operator*(const SE3& other) const { return compose(other); }
  Vector3 operator*(const Vector3& p) const { return act(p); }

  SE3 retract(const Vector6& delta) const { return compose(Exp(delta)); }
  Vector6 localCoordinates(const SE3& other) const { return between(other).Log(); }

  /// Adjoint in [omega; v] order: [[R, 0], [[t]x R, R]]; `T Exp(xi) T^-1 = Exp(Ad xi)`.
  Matrix6 Adjoint() const;
  Matrix4 matrix() const;

  const SO3& rotation() const { return R_; }
  const Vector3& translation() const { return t_; }
  Eigen::Quaterniond quaternion() const { return R_.quaternion(); }

  /// SE3 right Jacobian Jr(xi) and its inverse (6x6, [omega; v] order).
  static Matrix6 rightJacobian(const Vector6& xi);
  static Matrix6 rightJacobianInverse(const Vector6& xi);
  /// Lower-left block Q(v, omega) of the SE3 left Jacobian (Barfoot, eq. 7.86).
  static Matrix3 leftJacobianQ(const Vector3& omega, const Vector3& v);

  bool isApprox(const SE3& other, double tol = 1e-9) const;

 private:
  SO3 R_;
  Vector3 t_ = Vector3::Zero();
};

/// Pose3 is the name GTSAM users know.
using Pose3 = SE3;
using Rot3 = SO3;

std::ostream& operator<<(std::ostream& os, const SO3& R);
std::ostream& operator<<(std::ostream& os, const SE3& T);

}  // namespace lcl
