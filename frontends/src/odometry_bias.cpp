#include "lcl/frontends/odometry_bias.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

void OdometryBiasParams::validate() const {
  if (window_frames < 0) {
    throw InvalidArgument("bias_window_frames must be >= 0 (0: off), got " +
                          std::to_string(window_frames));
  }
  if (!(min_prior_fraction > 0.0 && min_prior_fraction <= 1.0)) {
    throw InvalidArgument("bias_min_prior_fraction must be in (0, 1], got " +
                          numberForMessage(min_prior_fraction));
  }
  if (!(smoothing > 0.0 && smoothing <= 1.0)) {
    throw InvalidArgument("bias_smoothing must be in (0, 1], got " + numberForMessage(smoothing));
  }
}

OdometryBiasEstimator::OdometryBiasEstimator(const OdometryBiasParams& params) : params_(params) {
  params_.validate();
}

void OdometryBiasEstimator::observe(FrameAccess& frames, const std::vector<bool>& has_prior) {
  if (!enabled()) return;
  const auto window = static_cast<std::size_t>(params_.window_frames);
  const std::size_t newest = frames.newest();
  // Windows [end - window, end) with end = newest + 1 - window, every window frames.
  if (newest + 1 < 2 * window || (newest + 1) % window != 0) return;
  const std::size_t end = newest + 1 - window;
  const std::size_t begin = end - window;
  // p_scr(k) = p_0 + D_k - M_k b: D_k the odometry displacement from `begin` in the world
  // (oriented by the estimate at `begin`), M_k the sum of the world rotations of the bodies the
  // per-frame biases were measured in. Least squares in (p_0, b) over the frames with priors.
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  Matrix3 R_world_body = frames.estimate(begin).rotation().matrix();
  Vector3 D = Vector3::Zero();
  Matrix3 M = Matrix3::Zero();
  std::size_t rows = 0;
  for (std::size_t k = begin; k < end; ++k) {
    if (k > begin) {
      const SE3 motion = frames.slamPose(k - 1).between(frames.slamPose(k));
      D += R_world_body * motion.translation();
      M += R_world_body;
      R_world_body = R_world_body * motion.rotation().matrix();
    }
    if (!has_prior[k]) continue;
    const std::optional<ScrMeasurement>& scr = frames.scr(k);
    if (!scr) continue;
    Eigen::Matrix<double, 3, 6> A;
    A << Matrix3::Identity(), -M;
    normal.noalias() += A.transpose() * A;
    rhs.noalias() += A.transpose() * (scr->T_world_body.translation() - D);
    ++rows;
  }
  if (static_cast<double>(rows) < params_.min_prior_fraction * static_cast<double>(window)) {
    return;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return;
  const Vector3 window_bias = ldlt.solve(rhs).tail<3>();
  if (!window_bias.allFinite()) return;
  bias_ = windows_used_ == 0 ? window_bias
                             : (1.0 - params_.smoothing) * bias_ + params_.smoothing * window_bias;
  ++windows_used_;
}

SE3 OdometryBiasEstimator::corrected(const SE3& T_prev_curr) const {
  if (windows_used_ == 0) return T_prev_curr;
  return SE3(T_prev_curr.rotation(), T_prev_curr.translation() - bias_);
}

}  // namespace lcl::frontends
