#include "lcl/io/extrinsics.hpp"

#include "lcl/core/exceptions.hpp"

namespace lcl::io {

Trajectory applyWorldFromOdom(const SE3& T_world_odom, const Trajectory& odom_trajectory) {
  Trajectory out = odom_trajectory;
  for (StampedPose& pose : out) pose.T_world_body = T_world_odom * pose.T_world_body;
  return out;
}

Trajectory applyBodyExtrinsic(const Trajectory& slam_body_trajectory,
                              const SE3& T_bodySlam_bodyScr) {
  Trajectory out = slam_body_trajectory;
  for (StampedPose& pose : out) pose.T_world_body = pose.T_world_body * T_bodySlam_bodyScr;
  return out;
}

SE3 worldFromOdomByFirstPose(const SE3& T_world_first, const Trajectory& odom_trajectory) {
  if (odom_trajectory.empty()) {
    throw InvalidArgument("worldFromOdomByFirstPose: empty trajectory");
  }
  return T_world_first * odom_trajectory.front().T_world_body.inverse();
}

SE3 ncltBodyFromPinSlamBody() {
  // p_pin = (x, -y, -z + 0.957) of p_nclt = (x, y, z), so p_nclt = Rx(pi) p_pin + (0, 0, 0.957).
  const SO3 Rx_pi = SO3::Exp(Vector3(kPi, 0.0, 0.0));
  return SE3(Rx_pi, Vector3(0.0, 0.0, 0.957));
}

}  // namespace lcl::io
