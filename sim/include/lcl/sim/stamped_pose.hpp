#pragma once
/// @file stamped_pose.hpp
/// The plain trajectory type the simulators read and write: a time and a pose per frame. The
/// simulators do not read files; `lcl synth` converts from and to lcl::io's trajectory types.

#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::sim {

/// One frame of a trajectory.
struct StampedPose {
  /// Frame time (s).
  double t = 0.0;
  /// Body pose in the trajectory's reference frame: the world for ground truth and SCR poses,
  /// the odometry frame (first pose = identity) for SLAM output.
  SE3 T_ref_body;
};

using Trajectory = std::vector<StampedPose>;

}  // namespace lcl::sim
