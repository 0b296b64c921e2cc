#pragma once
/// @file scr_error_model.hpp
/// Synthetic scene-coordinate-regression (SCR) poses: the ground truth with the errors an SCR
/// localizer such as SGLoc or LightLoc makes, plus RANSAC fit statistics consistent with them.
///
/// The error of frame k has three parts (docs/synth.md gives the calibration):
/// 1. A correlated error shared by neighbouring frames: an Ornstein-Uhlenbeck process over the
///    distance travelled, `x_k = phi x_{k-1} + sqrt(1 - phi^2) sigma n`, `phi = exp(-ds / L)`,
///    on 6 components — horizontal and vertical world position (m), yaw and tilt about body axes
///    (rad). An SCR network errs alike on similar scans, so the error wanders slowly.
/// 2. White noise per frame (RANSAC on a different sample of points each scan).
/// 3. Bursts of confident wrong poses: runs of consecutive frames placed at one wrong place, the
///    ground truth moved by one rigid offset `T_wrong_world` (a horizontal shift and a yaw about
///    the world up axis through the burst's middle position). Within a burst the relative motions
///    are exactly right, so a motion-consistency test alone cannot reject it, and the fit looks
///    good (high inlier ratio, low residual) as it does when a network recognises the wrong place.
/// Position errors are applied in the world (`t_scr = t_gt + dp`), rotation errors in the body
/// (`R_scr = R_gt Exp(dtheta)`), so ATE and ARE of the output are the norms of those parts.

#include <cstdint>
#include <string>
#include <vector>

#include "lcl/sim/stamped_pose.hpp"

namespace lcl::sim {

/// How the fit statistics depend on the error. For a normal frame, with `z` its error divided by
/// the profile's RMS error (about 1 on average):
///   inlier_ratio = clamp(ratio_at_zero_error - ratio_per_error * z + N(0, ratio_noise), 0.02,
///   0.99) inlier_rmse  = max(0.02, rmse_at_zero_error_m + rmse_per_error_m * z + N(0,
///   rmse_noise_m))
/// For a burst frame, ratio ~ N(burst_ratio_mean, burst_ratio_sd) and rmse ~ N(burst_rmse_mean_m,
/// burst_rmse_sd_m), clamped the same way: confident. num_points ~ N(points_mean, points_sd),
/// at least 50, for both.
struct FitStatsParams {
  double ratio_at_zero_error = 0.85;
  double ratio_per_error = 0.2;
  double ratio_noise = 0.08;
  double rmse_at_zero_error_m = 0.3;
  double rmse_per_error_m = 0.25;
  double rmse_noise_m = 0.08;
  double burst_ratio_mean = 0.8;
  double burst_ratio_sd = 0.06;
  double burst_rmse_mean_m = 0.35;
  double burst_rmse_sd_m = 0.08;
  double points_mean = 2800.0;
  double points_sd = 700.0;

  /// Throws InvalidArgument naming the field if a value is not finite, a ratio is outside
  /// [0, 1], or a spread or slope is negative.
  void validate() const;
};

struct ScrErrorParams {
  /// Stationary std of the correlated position error, per horizontal world axis (m).
  double horizontal_sigma_m = 0.5;
  /// Stationary std of the correlated position error along the world up axis (m).
  double vertical_sigma_m = 0.2;
  /// Stationary std of the correlated rotation error about the body yaw axis (rad).
  double yaw_sigma_rad = 0.05;
  /// Stationary std of the correlated rotation error about each body tilt axis (rad).
  double tilt_sigma_rad = 0.02;
  /// Correlation length of the correlated error (m travelled); must be > 0.
  double correlation_length_m = 20.0;
  /// White position noise per frame, per axis (m).
  double white_translation_sigma_m = 0.15;
  /// White rotation noise per frame, per axis (rad).
  double white_rotation_sigma_rad = 0.01;

  /// Fraction of frames inside bursts, in [0, 0.95].
  double burst_fraction = 0.06;
  /// Burst lengths are log-uniform in [burst_min_frames, burst_max_frames] (frames, >= 1).
  int burst_min_frames = 2;
  int burst_max_frames = 20;
  /// Horizontal offset of a burst's wrong place, log-uniform in [min, max] (m, > 0), random
  /// direction.
  double burst_offset_min_m = 5.0;
  double burst_offset_max_m = 50.0;
  /// Yaw of a burst's wrong place, log-uniform in [min, max] (rad, > 0), random sign.
  double burst_yaw_min_rad = 0.05;
  double burst_yaw_max_rad = 0.6;
  /// Probability that a burst's yaw is also turned by pi (a road driven the other way).
  double burst_flip_probability = 0.0;

  FitStatsParams fit;
  /// Yaw axis in the body frame (unit vector, see dominantRotationAxis()); the world up axis is
  /// the mean of `R_gt(k) * yaw_axis_body` over the trajectory.
  Vector3 yaw_axis_body = Vector3::UnitZ();
  /// Seed of the generator; the same seed and input give the same output on every platform.
  std::uint64_t seed = 1;

  /// Throws InvalidArgument naming the field and value on a negative, non-finite or
  /// inconsistent (min > max) value, or a yaw axis that is not a unit vector.
  void validate() const;
};

/// One synthetic SCR output.
struct ScrFrame {
  double t = 0.0;              ///< frame time (s), copied from the ground truth
  SE3 T_world_body;            ///< the SCR pose
  double inlier_ratio = 0.0;   ///< RANSAC inlier fraction in [0, 1]
  double inlier_rmse_m = 0.0;  ///< RMS scene-coordinate residual of the inliers (m)
  int num_points = 0;          ///< points in the fit
  bool in_burst = false;       ///< ground-truth label: frame belongs to a wrong-place burst
};

struct ScrSimResult {
  std::vector<ScrFrame> frames;  ///< one per ground-truth frame
  std::size_t burst_count = 0;   ///< number of bursts
  std::size_t burst_frames = 0;  ///< frames inside bursts
};

/// SCR poses for every frame of `gt` (world frame). Throws InvalidArgument if `gt` is empty or
/// the params are invalid.
ScrSimResult simulateScr(const Trajectory& gt, const ScrErrorParams& params);

/// The SCR poses of `result` as a plain trajectory (for frameErrors()).
Trajectory toTrajectory(const ScrSimResult& result);

/// Profile calibrated to SGLoc on NCLT (paper Table 1: 1.7 m / 4.0 deg mean error): mostly
/// correlated error, 6 % of frames in short confident bursts.
ScrErrorParams sglocProfile();
/// Profile calibrated to LightLoc cross-domain on HeLiPR DCC (paper Table 6: 12.8 m / 10.1 deg):
/// larger errors, over 40 % of frames in bursts of hundreds of frames, some with reversed heading.
ScrErrorParams lightlocCrossProfile();
/// The profile called `name` ("sgloc" or "lightloc-cross"); throws InvalidArgument otherwise.
ScrErrorParams scrProfile(const std::string& name);
/// Names accepted by scrProfile().
std::vector<std::string> scrProfileNames();

}  // namespace lcl::sim
