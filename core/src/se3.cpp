#include "lcl/core/se3.hpp"

#include <cmath>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

constexpr double kSmallAngle = 1e-2;

Vector3 rotationPart(const Vector6& xi) { return xi.head<3>(); }
Vector3 translationPart(const Vector6& xi) { return xi.tail<3>(); }

/// Jr^-1(xi) below kSmallAngle from its series sum_n B_n ad^n / n! (B_1 = +1/2) to ad^6, with
/// ad = [[W, 0], [V, W]], W = hat(omega), V = hat(v): the ad^8 term is below 1e-19 (1 + |v|)
/// there. Diagonal blocks I + W/2 + a W^2; the lower left V/2 + a P + b W P W, where
/// P = W V + V W = v omega^T + omega v^T - 2 (omega.v) I and W P W = -2 (omega.v) W^2 (from
/// W^3 = -theta^2 W and W V W = -(omega.v) W). No 3x3 product, against nine for -Jr^-1 Q Jr^-1.
Matrix6 rightJacobianInverseSeries(const Vector3& omega, const Vector3& v) {
  const double t2 = omega.squaredNorm();
  const double a = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  const double b = -1.0 / 720.0 - t2 / 15120.0;
  const double omega_v = omega.dot(v);
  const Matrix3 W = SO3::hat(omega);
  const Matrix3 W2 = omega * omega.transpose() - t2 * Matrix3::Identity();
  const Matrix3 P =
      v * omega.transpose() + omega * v.transpose() - 2.0 * omega_v * Matrix3::Identity();
  Matrix6 J;
  J.topLeftCorner<3, 3>() = Matrix3::Identity() + 0.5 * W + a * W2;
  J.topRightCorner<3, 3>().setZero();
  J.bottomLeftCorner<3, 3>() = 0.5 * SO3::hat(v) + a * P - 2.0 * b * omega_v * W2;
  J.bottomRightCorner<3, 3>() = J.topLeftCorner<3, 3>();
  return J;
}

}  // namespace

SE3 SE3::fromMatrix(const Matrix4& T) {
  if (!T.allFinite()) throw NumericalError("SE3::fromMatrix: matrix is not finite");
  return SE3(SO3::fromMatrix(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>());
}

SE3 SE3::Exp(const Vector6& xi, Matrix6* J_out_xi) {
  const Vector3 omega = rotationPart(xi);
  if (J_out_xi) *J_out_xi = rightJacobian(xi);
  return SE3(SO3::Exp(omega), SO3::leftJacobian(omega) * translationPart(xi));
}

Vector6 SE3::Log(Matrix6* J_out_this) const {
  const Vector3 omega = R_.Log();
  Vector6 xi;
  xi << omega, SO3::leftJacobianInverse(omega) * t_;
  if (J_out_this) *J_out_this = rightJacobianInverse(xi);
  return xi;
}

SE3 SE3::inverse(Matrix6* J_out_this) const {
  if (J_out_this) *J_out_this = -Adjoint();
  const SO3 R_inv = R_.inverse();
  return SE3(R_inv, -(R_inv * t_));
}

SE3 SE3::compose(const SE3& other, Matrix6* J_out_this, Matrix6* J_out_other) const {
  if (J_out_this) *J_out_this = other.inverse().Adjoint();
  if (J_out_other) J_out_other->setIdentity();
  return SE3(R_ * other.R_, R_ * other.t_ + t_);
}

SE3 SE3::between(const SE3& other, Matrix6* J_out_this, Matrix6* J_out_other) const {
  const SO3 R_inv = R_.inverse();
  const SE3 result(R_inv * other.R_, R_inv * (other.t_ - t_));  // this^-1 * other, one rotation
  if (J_out_this) *J_out_this = -result.inverse().Adjoint();
  if (J_out_other) J_out_other->setIdentity();
  return result;
}

Vector3 SE3::act(const Vector3& p, Matrix36* J_out_this, Matrix3* J_out_p) const {
  const Matrix3 R = R_.matrix();
  if (J_out_this) {
    J_out_this->leftCols<3>() = -R * SO3::hat(p);
    J_out_this->rightCols<3>() = R;
  }
  if (J_out_p) *J_out_p = R;
  return R * p + t_;
}

Matrix6 SE3::Adjoint() const {
  const Matrix3 R = R_.matrix();
  Matrix6 Ad;
  Ad << R, Matrix3::Zero(), SO3::hat(t_) * R, R;
  return Ad;
}

Matrix4 SE3::matrix() const {
  Matrix4 T = Matrix4::Identity();
  T.topLeftCorner<3, 3>() = R_.matrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

Matrix3 SE3::leftJacobianQ(const Vector3& omega, const Vector3& v) {
  const double theta = omega.norm();
  const double t2 = theta * theta;
  double c1, c2, c3;
  if (theta < kSmallAngle) {
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double s = std::sin(theta), c = std::cos(theta);
    c1 = (theta - s) / (t2 * theta);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t2 * t2 * theta);
  }
  const Matrix3 W = SO3::hat(omega);
  const Matrix3 V = SO3::hat(v);
  const Matrix3 WV = W * V;
  const Matrix3 VW = V * W;
  const Matrix3 WVW = WV * W;
  return 0.5 * V + c1 * (WV + VW + WVW) + c2 * (W * WV + VW * W - 3.0 * WVW) +
         c3 * (WVW * W + W * WVW);
}

Matrix6 SE3::rightJacobian(const Vector6& xi) {
  // Jr(xi) = Jl(-xi) = [[Jr(w), 0], [Q(-v, -w), Jr(w)]]
  const Vector3 omega = rotationPart(xi);
  const Matrix3 Jr = SO3::rightJacobian(omega);
  Matrix6 J;
  J << Jr, Matrix3::Zero(), leftJacobianQ(-omega, -translationPart(xi)), Jr;
  return J;
}

Matrix6 SE3::rightJacobianInverse(const Vector6& xi) {
  const Vector3 omega = rotationPart(xi);
  if (omega.squaredNorm() < kSmallAngle * kSmallAngle) {
    return rightJacobianInverseSeries(omega, translationPart(xi));
  }
  const Matrix3 Jr_inv = SO3::rightJacobianInverse(omega);
  const Matrix3 Q = leftJacobianQ(-omega, -translationPart(xi));
  Matrix6 J;
  J << Jr_inv, Matrix3::Zero(), -Jr_inv * Q * Jr_inv, Jr_inv;
  return J;
}

bool SE3::isApprox(const SE3& other, double tol) const {
  return R_.isApprox(other.R_, tol) && (t_ - other.t_).norm() <= tol;
}

std::ostream& operator<<(std::ostream& os, const SO3& R) {
  const Vector3 w = R.Log();
  return os << "SO3(omega=[" << w.x() << ", " << w.y() << ", " << w.z() << "])";
}

std::ostream& operator<<(std::ostream& os, const SE3& T) {
  const Vector3& t = T.translation();
  return os << "SE3(t=[" << t.x() << ", " << t.y() << ", " << t.z() << "], " << T.rotation() << ")";
}

}  // namespace lcl
