// Writers of the trajectory formats of trajectory.hpp.
#include <cmath>
#include <cstdint>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/nclt.hpp"
#include "lcl/io/trajectory.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

void writeKittiPose(std::ostream& os, const SE3& T) {
  const Matrix4 M = T.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) os << (r + c > 0 ? " " : "") << detail::Exact{M(r, c)};
  }
}

void writeNcltPose(std::ostream& os, const StampedPose& pose) {
  const Vector3& t = pose.T_world_body.translation();
  const Vector3 rpy = ncltRollPitchYaw(pose.T_world_body.rotation());
  using detail::Exact;
  os << static_cast<std::int64_t>(std::llround(pose.t * 1e6)) << ',' << Exact{t.x()} << ','
     << Exact{t.y()} << ',' << Exact{t.z()} << ',' << Exact{rpy.x()} << ',' << Exact{rpy.y()} << ','
     << Exact{rpy.z()};
}

void writeHeliprPose(std::ostream& os, const StampedPose& pose) {
  const double whole_s = std::floor(pose.t);
  const auto ns = static_cast<std::int64_t>(whole_s) * 1000000000 +
                  static_cast<std::int64_t>(std::llround((pose.t - whole_s) * 1e9));
  os << ns << ' ';
  detail::writeTumPose(os, pose.T_world_body);
}

}  // namespace

void writeTrajectory(const std::string& path, const Trajectory& trajectory,
                     TrajectoryFormat format) {
  if (format == TrajectoryFormat::kAuto) {
    throw InvalidArgument("writeTrajectory: name a format for '" + path + "', not auto");
  }
  writeFileAtomically(path, [&](std::ostream& os) {
    for (const StampedPose& pose : trajectory) {
      switch (format) {
        case TrajectoryFormat::kTum:
          os << detail::Exact{pose.t} << ' ';
          detail::writeTumPose(os, pose.T_world_body);
          break;
        case TrajectoryFormat::kKitti:
          writeKittiPose(os, pose.T_world_body);
          break;
        case TrajectoryFormat::kNclt:
          writeNcltPose(os, pose);
          break;
        case TrajectoryFormat::kHelipr:
          writeHeliprPose(os, pose);
          break;
        case TrajectoryFormat::kAuto:
          break;
      }
      os << '\n';
    }
  });
}

void writeTimes(const std::string& path, const Trajectory& trajectory) {
  writeFileAtomically(path, [&](std::ostream& os) {
    for (const StampedPose& pose : trajectory) os << detail::Exact{pose.t} << '\n';
  });
}

}  // namespace lcl::io
