#include "lcl/io/nclt.hpp"

#include <algorithm>
#include <cmath>

namespace lcl::io {

SO3 ncltRotation(double roll, double pitch, double yaw) {
  const Eigen::AngleAxisd Rz(yaw, Vector3::UnitZ());
  const Eigen::AngleAxisd Ry(pitch, Vector3::UnitY());
  const Eigen::AngleAxisd Rx(roll, Vector3::UnitX());
  return SO3(Eigen::Quaterniond(Rz * Ry * Rx));
}

Vector3 ncltRollPitchYaw(const SO3& R) {
  const Matrix3 M = R.matrix();
  // M(2,0) = -sin(pitch); the other angles from the remaining row and column.
  const double pitch = std::asin(std::clamp(-M(2, 0), -1.0, 1.0));
  const double roll = std::atan2(M(2, 1), M(2, 2));
  const double yaw = std::atan2(M(1, 0), M(0, 0));
  return Vector3(roll, pitch, yaw);
}

}  // namespace lcl::io
