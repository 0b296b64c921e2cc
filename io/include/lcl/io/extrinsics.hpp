#pragma once
/// @file extrinsics.hpp
/// The explicit frame changes between producers (DESIGN.md, "Real outputs lcl reads as they
/// are"): a SLAM trajectory lives in its own odometry frame (its first pose is usually the
/// identity) and its own body frame; an SCR localizer in the map's world frame and its body
/// frame. Nothing here is applied implicitly; callers say which transform they mean.

#include <string>
#include <vector>

#include "lcl/core/se3.hpp"
#include "lcl/io/loops.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl::io {

/// `T_world_body = T_world_odom * T_odom_body` for every pose: moves a SLAM trajectory given as
/// `T_odom_body` into the world frame.
Trajectory applyWorldFromOdom(const SE3& T_world_odom, const Trajectory& odom_trajectory);

/// `T_world_bodyScr = T_world_bodySlam * T_bodySlam_bodyScr` for every pose: expresses a
/// trajectory of the SLAM body frame as poses of the SCR body frame.
Trajectory applyBodyExtrinsic(const Trajectory& slam_body_trajectory,
                              const SE3& T_bodySlam_bodyScr);

/// The same for loop closures measured between SLAM body poses: between the SCR body poses
/// the measurement is `E^-1 T_i_j E` (E = T_bodySlam_bodyScr), and its information over the new
/// tangent is `Ad_E^T Λ Ad_E`, so that every loop's whitened error is unchanged.
std::vector<LoopClosure> applyBodyExtrinsic(std::vector<LoopClosure> loops,
                                            const SE3& T_bodySlam_bodyScr);

/// `T_bodySlam_bodyScr` as a command line gives it: `"tx ty tz qx qy qz qw"` (TUM order; the
/// quaternion within TrajectoryReadOptions::quaternion_tolerance of unit norm, normalized) or
/// the name `nclt-pin-slam`, PIN-SLAM's NCLT body as the SLAM body and NCLT's as the SCR and
/// ground-truth body (the inverse of ncltBodyFromPinSlamBody()). Throws InvalidArgument quoting
/// the text and the problem.
SE3 parseBodyExtrinsic(const std::string& text);

/// A pose as a command line gives it, `"tx ty tz qx qy qz qw"` (TUM order; the quaternion within
/// TrajectoryReadOptions::quaternion_tolerance of unit norm, normalized; the translation within
/// 1e8 m). Throws InvalidArgument "`what` 'text': problem (expected `expected`)".
SE3 parsePoseText(const std::string& text, const std::string& what,
                  const std::string& expected = "'tx ty tz qx qy qz qw'");

/// `T_world_odom` that maps the first pose of `odom_trajectory` onto `T_world_first`
/// (`T_world_first * T_odom_first^-1`). Throws InvalidArgument if the trajectory is empty.
SE3 worldFromOdomByFirstPose(const SE3& T_world_first, const Trajectory& odom_trajectory);

/// PIN-SLAM's NCLT body frame in NCLT's (z-down) body frame: PIN-SLAM's points are
/// `(x, -y, -z + 0.957)` of NCLT's, i.e. a rotation of pi about x and a 0.957 m offset
/// (DESIGN.md). Returns `T_ncltBody_pinBody`.
SE3 ncltBodyFromPinSlamBody();

}  // namespace lcl::io
