#include "lcl/io/extrinsics.hpp"

#include <cmath>
#include <sstream>

#include "lcl/core/exceptions.hpp"
#include "trajectory_parsing.hpp"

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

std::vector<LoopClosure> applyBodyExtrinsic(std::vector<LoopClosure> loops,
                                            const SE3& T_bodySlam_bodyScr) {
  const SE3& E = T_bodySlam_bodyScr;
  const Matrix6 Ad_E = E.Adjoint();
  for (LoopClosure& loop : loops) {
    loop.T_i_j = E.inverse() * loop.T_i_j * E;
    loop.information = Ad_E.transpose() * loop.information * Ad_E;
  }
  return loops;
}

SE3 parseBodyExtrinsic(const std::string& text) {
  if (text == "nclt-pin-slam") return ncltBodyFromPinSlamBody().inverse();
  return parsePoseText(text, "body extrinsic", "'tx ty tz qx qy qz qw' or nclt-pin-slam");
}

SE3 parsePoseText(const std::string& text, const std::string& what, const std::string& expected) {
  const auto fail = [&](const std::string& problem) {
    return InvalidArgument(what + " '" + text + "': " + problem + " (expected " + expected + ")");
  };
  std::istringstream in(text);
  std::vector<double> v;
  for (std::string token; in >> token;) {
    double x = 0.0;
    if (!detail::parseDecimal(token, x) || !std::isfinite(x)) {
      throw fail("'" + token + "' is not a finite number");
    }
    v.push_back(x);
  }
  if (v.size() != 7) throw fail(std::to_string(v.size()) + " numbers");
  for (int k = 0; k < 3; ++k) {
    if (!(std::abs(v[k]) <= detail::kMaxCoordinateM)) {
      throw fail("translation " + numberForMessage(v[k]) + " m is beyond 1e8 m");
    }
  }
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(std::abs(q.norm() - 1.0) <= TrajectoryReadOptions{}.quaternion_tolerance)) {
    throw fail("quaternion norm " + numberForMessage(q.norm()) + " is not 1");
  }
  return SE3(SO3(q), Vector3(v[0], v[1], v[2]));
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
