#pragma once
/// @file trajectory_error.hpp
/// Per-frame absolute errors of an estimate against ground truth, without alignment, and the
/// few trajectory properties the simulators need (distance travelled, yaw axis). The full
/// metric suite (RPE/100 m, Umeyama alignment, plots) lives in lcl::eval; these are here so that
/// lcl::sim can report the realised error of what it generated without depending on eval.

#include <vector>

#include "lcl/sim/stamped_pose.hpp"

namespace lcl::sim {

/// Summary of absolute errors over frames.
struct ErrorStats {
  std::size_t frames = 0;
  double mean_translation_m = 0.0;    ///< ATE: mean ||t_est - t_gt|| (m)
  double median_translation_m = 0.0;  ///< median ||t_est - t_gt|| (m)
  double rmse_translation_m = 0.0;    ///< sqrt(mean ||t_est - t_gt||^2) (m)
  double max_translation_m = 0.0;     ///< max ||t_est - t_gt|| (m)
  double mean_rotation_rad = 0.0;     ///< ARE: mean angle of R_gt^T R_est (rad)
  double end_point_m = 0.0;           ///< ||t_est(last) - t_gt(last)|| (m)
};

/// Per-frame translation errors (m) and rotation-angle errors (rad), frame k against frame k.
struct FrameErrors {
  std::vector<double> translation_m;
  std::vector<double> rotation_rad;
};

/// Frame-by-frame errors of `estimate` against `gt`, both in the same reference frame (no
/// alignment). Throws InvalidArgument if the sizes differ or the trajectories are empty.
FrameErrors frameErrors(const Trajectory& estimate, const Trajectory& gt);

/// Summary of `errors` (all frames, or only those with `mask[k]` true when a mask is given).
/// Throws InvalidArgument if the mask size differs from the error count.
ErrorStats summarize(const FrameErrors& errors, const std::vector<bool>* mask = nullptr);

/// Errors of a SLAM trajectory in its odometry frame (first pose identity) after mapping it into
/// the world by the ground truth's first pose: `T_world_body = T_gt(0) * T_odom_body`. This is
/// the "first pose anchored" SLAM-only error. Throws InvalidArgument on size mismatch / empty.
ErrorStats anchoredErrors(const Trajectory& slam_odom, const Trajectory& gt);

/// Cumulative distance travelled at each frame (m): `out[0] = 0`,
/// `out[k] = out[k-1] + ||t_k - t_{k-1}||`.
std::vector<double> distanceTravelled(const Trajectory& trajectory);

/// The body axis about which the trajectory turns most (a unit vector in the body frame, with
/// the sign of the net turning): the yaw axis of a ground vehicle, whatever the body frame
/// convention (KITTI cam0: -y, NCLT: -z, MulRan LiDAR: +z). Returns +z for a trajectory that does
/// not turn. Throws InvalidArgument if it has fewer than 2 poses.
Vector3 dominantRotationAxis(const Trajectory& trajectory);

/// Re-bases a trajectory so that its first pose is the identity: `T_odom_body(k) =
/// T_ref_body(0)^-1 * T_ref_body(k)`. Used for real odometry estimates (SiMpLE, PIN-SLAM) that
/// start elsewhere. Throws InvalidArgument if empty.
Trajectory rebaseToIdentity(const Trajectory& trajectory);

}  // namespace lcl::sim
