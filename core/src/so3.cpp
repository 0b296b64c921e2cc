#include "lcl/core/so3.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

// Below this angle (rad) the series expansions replace the closed forms, whose cancellation
// error grows like eps / theta^2 (docs/math/lie_groups.md).
constexpr double kSmallAngle = 1e-2;

// (theta - sin theta) / theta^3
double sinCoefficient(double theta) {
  const double t2 = theta * theta;
  if (theta < kSmallAngle) return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  return (theta - std::sin(theta)) / (t2 * theta);
}

// (1 - cos theta) / theta^2, written without cancellation.
double cosCoefficient(double theta) {
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    return 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  }
  const double s = std::sin(0.5 * theta) / theta;
  return 2.0 * s * s;
}

}  // namespace

SO3::SO3(const Eigen::Quaterniond& q) {
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    std::ostringstream msg;
    msg << "SO3: quaternion (w=" << q.w() << ", x=" << q.x() << ", y=" << q.y() << ", z=" << q.z()
        << ") is zero or not finite";
    throw NumericalError(msg.str());
  }
  q_ = Eigen::Quaterniond(q.coeffs() / n);
}

SO3 SO3::fromMatrix(const Matrix3& R) {
  if (!R.allFinite()) throw NumericalError("SO3::fromMatrix: matrix is not finite");
  if ((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
      R.determinant() > 0) {
    return SO3(Eigen::Quaterniond(R));
  }
  // Nearest rotation in the Frobenius norm: U diag(1, 1, det(U V^T)) V^T.
  const Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 D = Matrix3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return SO3(Eigen::Quaterniond(Matrix3(svd.matrixU() * D * svd.matrixV().transpose())));
}

SO3 SO3::Exp(const Vector3& omega, Matrix3* J_out_omega) {
  const double theta = omega.norm();
  const double half = 0.5 * theta;
  // sin(theta/2) / theta, with its series near 0.
  const double k = theta < kSmallAngle ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  SO3 R;
  R.q_ = Eigen::Quaterniond(std::cos(half), k * omega.x(), k * omega.y(), k * omega.z());
  if (J_out_omega) *J_out_omega = rightJacobian(omega);
  return R;
}

Vector3 SO3::Log(Matrix3* J_out_this) const {
  // q and -q are the same rotation; take w >= 0 so that the angle lies in [0, pi].
  const double sign = q_.w() < 0 ? -1.0 : 1.0;
  const double w = sign * q_.w();
  const Vector3 v = sign * q_.vec();
  const double n = v.norm();
  Vector3 omega;
  if (n < 1e-8) {
    // theta = 2 atan2(n, w) ≈ 2 n / w (1 - n^2 / (3 w^2))
    omega = (2.0 / w) * (1.0 - n * n / (3.0 * w * w)) * v;
  } else {
    omega = (2.0 * std::atan2(n, w) / n) * v;
  }
  if (J_out_this) *J_out_this = rightJacobianInverse(omega);
  return omega;
}

SO3 SO3::inverse(Matrix3* J_out_this) const {
  if (J_out_this) *J_out_this = -matrix();
  SO3 R;
  R.q_ = q_.conjugate();
  return R;
}

SO3 SO3::compose(const SO3& other, Matrix3* J_out_this, Matrix3* J_out_other) const {
  if (J_out_this) *J_out_this = other.matrix().transpose();
  if (J_out_other) J_out_other->setIdentity();
  SO3 R;
  R.q_ = q_ * other.q_;
  // Renormalize cheaply so that long chains of compositions stay on the group.
  R.q_.coeffs() *= 1.5 - 0.5 * R.q_.squaredNorm();
  return R;
}

SO3 SO3::between(const SO3& other, Matrix3* J_out_this, Matrix3* J_out_other) const {
  const SO3 result = inverse().compose(other);
  if (J_out_this) *J_out_this = -result.matrix().transpose();
  if (J_out_other) J_out_other->setIdentity();
  return result;
}

Vector3 SO3::act(const Vector3& p, Matrix3* J_out_this, Matrix3* J_out_p) const {
  if (!J_out_this && !J_out_p) return q_ * p;  // Eigen's quaternion rotation, no matrix
  const Matrix3 R = matrix();
  if (J_out_this) *J_out_this = -R * hat(p);
  if (J_out_p) *J_out_p = R;
  return R * p;
}

double SO3::angle() const { return 2.0 * std::atan2(q_.vec().norm(), std::abs(q_.w())); }

Matrix3 SO3::hat(const Vector3& a) {
  Matrix3 A;
  A << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return A;
}

Vector3 SO3::vee(const Matrix3& A) { return Vector3(A(2, 1), A(0, 2), A(1, 0)); }

Matrix3 SO3::rightJacobian(const Vector3& omega) {
  const double theta = omega.norm();
  const Matrix3 W = hat(omega);
  return Matrix3::Identity() - cosCoefficient(theta) * W + sinCoefficient(theta) * W * W;
}

Matrix3 SO3::rightJacobianInverse(const Vector3& omega) {
  const double theta = omega.norm();
  const Matrix3 W = hat(omega);
  double c;  // 1/theta^2 - (1 + cos theta) / (2 theta sin theta)
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    c = 1.0 / (theta * theta) - 0.5 / (theta * std::tan(0.5 * theta));
  }
  return Matrix3::Identity() + 0.5 * W + c * W * W;
}

bool SO3::isApprox(const SO3& other, double tol) const { return between(other).angle() <= tol; }

}  // namespace lcl
