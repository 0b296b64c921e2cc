#include "lcl/io/scr_poses.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

ScrFitStats parseFit(const std::string& path, const detail::DataLine& line,
                     const std::vector<std::string>& fields, const std::vector<double>& v) {
  ScrFitStats fit;
  fit.inlier_ratio = v[8];
  fit.inlier_rmse = v[9];
  std::int64_t num_points = 0;
  if (!(fit.inlier_ratio >= 0.0 && fit.inlier_ratio <= 1.0)) {
    throw ParseError(path, line.number, "inlier_ratio " + fields[8] + " is not in [0, 1]");
  }
  if (!(fit.inlier_rmse >= 0.0)) {
    throw ParseError(path, line.number, "inlier_rmse " + fields[9] + " is negative");
  }
  if (!detail::parseInteger(fields[10], &num_points) || num_points < 0) {
    throw ParseError(path, line.number,
                     "num_points '" + fields[10] + "' is not a non-negative integer");
  }
  if (num_points > std::numeric_limits<std::int32_t>::max()) {
    throw ParseError(path, line.number,
                     "num_points " + fields[10] + " is implausibly large (above 2^31 - 1)");
  }
  fit.num_points = static_cast<std::size_t>(num_points);
  return fit;
}

}  // namespace

std::vector<ScrObservation> readScrPoses(const std::string& path, double quaternion_tolerance) {
  const std::vector<detail::DataLine> lines = detail::readDataLines(path);
  detail::checkNotEmpty(path, lines);
  std::vector<ScrObservation> observations;
  observations.reserve(lines.size());
  // Integer nanoseconds in the first line's time: the whole file's times are (as readTrajectory
  // reads a HeLiPR file), so that SCR and SLAM files stamped alike are read alike.
  const bool nanoseconds = detail::isNanosecondTime(detail::splitFields(lines[0].text)[0]);
  for (const detail::DataLine& line : lines) {
    const std::vector<std::string> fields = detail::splitFields(line.text);
    detail::checkFieldCount(path, line, fields.size(), {8, 11},
                            "'t tx ty tz qx qy qz qw [inlier_ratio inlier_rmse num_points]'");
    const std::vector<double> v = detail::parseNumbers(path, line, fields);
    ScrObservation obs;
    obs.t = nanoseconds ? detail::secondsOfNanosecondTime(path, line, fields[0]) : v[0];
    const SO3 R =
        detail::rotationFromQuaternion(path, line, v[7], v[4], v[5], v[6], quaternion_tolerance);
    obs.T_world_body = SE3(R, Vector3(v[1], v[2], v[3]));
    detail::checkTranslation(path, line, obs.T_world_body.translation());
    if (fields.size() == 11) obs.fit = parseFit(path, line, fields, v);
    if (!observations.empty()) detail::checkTimeOrder(path, line, obs.t, observations.back().t);
    observations.push_back(obs);
  }
  return observations;
}

void writeScrPoses(const std::string& path, const std::vector<ScrObservation>& observations) {
  writeFileAtomically(path, [&](std::ostream& os) {
    for (const ScrObservation& obs : observations) {
      os << detail::Exact{obs.t} << ' ';
      detail::writeTumPose(os, obs.T_world_body);
      if (obs.fit) {
        os << ' ' << detail::Exact{obs.fit->inlier_ratio} << ' '
           << detail::Exact{obs.fit->inlier_rmse} << ' ' << obs.fit->num_points;
      }
      os << '\n';
    }
  });
}

Trajectory toTrajectory(const std::vector<ScrObservation>& observations) {
  Trajectory trajectory;
  trajectory.reserve(observations.size());
  for (const ScrObservation& obs : observations) trajectory.push_back({obs.t, obs.T_world_body});
  return trajectory;
}

}  // namespace lcl::io
