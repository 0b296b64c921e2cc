#pragma once
/// @file drift_model.hpp
/// Synthetic SLAM odometry with drift: the relative motions of a ground-truth trajectory,
/// perturbed the way LiDAR odometry drifts, chained from the identity.
///
/// Model, per frame k with GT motion `T_prev_curr = T_gt(k-1)^-1 T_gt(k)` of length s_k (m):
///   scale error   c_k = scale_bias + w_c,   w_c += N(0, scale_walk^2 s_k)          (unitless)
///   yaw-rate error y_k = yaw_bias + w_y,    w_y += N(0, yaw_walk^2 s_k)            (rad/m)
///   translation   t' = (1 + c_k) t + n_t,   n_t ~ N(0, translation_noise^2 s_k I3)
///   rotation      R' = R Exp(a y_k s_k + n_r), n_r ~ N(0, rotation_noise^2 s_k I3)
///   T_odom_body(0) = I,  T_odom_body(k) = T_odom_body(k-1) * (R', t')
/// where `a` is the body yaw axis. Errors scale with distance, so a standing vehicle does not
/// drift. The random walks make the drift rate itself wander, as real odometry's does between
/// feature-rich and degenerate stretches.

#include <cstdint>

#include "lcl/sim/stamped_pose.hpp"

namespace lcl::sim {

struct DriftParams {
  /// Constant scale error of the translations (unitless; 0.002 = 0.2 % long).
  double scale_bias = 0.003;
  /// Random-walk density of the scale error (1/sqrt(m)).
  double scale_walk_per_sqrt_m = 2e-5;
  /// Constant yaw-rate error (rad per metre travelled).
  double yaw_bias_rad_per_m = 3e-6;
  /// Random-walk density of the yaw-rate error (rad/m per sqrt(m)).
  double yaw_walk_rad_per_m_per_sqrt_m = 2e-7;
  /// White noise on each translation (m per sqrt(m) travelled, per axis).
  double translation_noise_m_per_sqrt_m = 0.005;
  /// White noise on each rotation (rad per sqrt(m) travelled, per axis).
  double rotation_noise_rad_per_sqrt_m = 7e-5;
  /// Yaw axis in the body frame (unit vector, see dominantRotationAxis()).
  Vector3 yaw_axis_body = Vector3::UnitZ();
  /// Seed of the generator; the same seed and input give the same output on every platform.
  std::uint64_t seed = 1;

  /// Throws InvalidArgument naming the field and value if a value is negative, not finite,
  /// the scale bias is <= -1, or the yaw axis is not a unit vector (|norm - 1| > 1e-6).
  void validate() const;
};

/// Drifting odometry of `gt` (any reference frame): same times, first pose identity, in the
/// odometry frame. Throws InvalidArgument if `gt` is empty or the params are invalid.
Trajectory simulateDrift(const Trajectory& gt, const DriftParams& params);

}  // namespace lcl::sim
