#pragma once
/// @file alignment.hpp
/// How an estimated trajectory is put into the ground truth's world frame before absolute
/// errors are measured. Fused and SCR trajectories are already globally referenced (kNone);
/// SLAM-only trajectories start at the identity of their own odometry frame and are mapped by
/// the ground truth's first pose (kFirstPose, the paper's setup) or by the least-squares rigid
/// fit of all positions (kSe3, Umeyama/Kabsch without scale, lcl::alignRigid).

#include <string>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::eval {

enum class Alignment { kNone, kFirstPose, kSe3 };

/// "none", "first", "se3".
const char* toString(Alignment alignment);
/// Inverse of toString; throws InvalidArgument naming the text.
Alignment parseAlignment(const std::string& name);

/// `T_gt_est` mapping estimated poses into the ground truth's world frame:
/// identity (kNone), `T_gt[0] * T_est[0]^-1` (kFirstPose), or the rigid fit of the positions
/// (kSe3, needs >= 3 pairs). `T_world_est` and `T_world_gt` are associated pairs, same length.
/// Throws InvalidArgument if they differ in length or are empty.
SE3 alignmentTransform(const std::vector<SE3>& T_world_est, const std::vector<SE3>& T_world_gt,
                       Alignment alignment);

}  // namespace lcl::eval
