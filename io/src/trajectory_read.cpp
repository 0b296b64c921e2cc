// Readers of the trajectory formats of trajectory.hpp and the format detection.
#include <cstdint>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/nclt.hpp"
#include "lcl/io/trajectory.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

using detail::DataLine;

// TUM and HeLiPR share the pose columns; only the time column differs.
StampedPose parseTumLike(const std::string& path, const DataLine& line,
                         const TrajectoryReadOptions& options, bool nanoseconds) {
  const std::vector<std::string> fields = detail::splitFields(line.text);
  detail::checkFieldCount(path, line, fields.size(), {8, 11},
                          "8 columns 't tx ty tz qx qy qz qw' (or 11 with SCR fit statistics)");
  const std::vector<double> v = detail::parseNumbers(path, line, fields);
  StampedPose pose;
  pose.t = nanoseconds ? detail::secondsOfNanosecondTime(path, line, fields[0]) : v[0];
  const SO3 R = detail::rotationFromQuaternion(path, line, v[7], v[4], v[5], v[6],
                                               options.quaternion_tolerance);
  pose.T_world_body = SE3(R, Vector3(v[1], v[2], v[3]));
  return pose;
}

StampedPose parseKitti(const std::string& path, const DataLine& line) {
  const std::vector<std::string> fields = detail::splitFields(line.text);
  detail::checkFieldCount(path, line, fields.size(), {12}, "12 numbers (row-major 3x4)");
  const std::vector<double> v = detail::parseNumbers(path, line, fields);
  Matrix4 M = Matrix4::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  }
  const Matrix3 R = M.topLeftCorner<3, 3>();
  const double orthogonality = (R.transpose() * R - Matrix3::Identity()).norm();
  if (!(orthogonality <= 1e-2) || !(R.determinant() > 0.0)) {
    throw ParseError(
        path, line.number,
        "3x3 block is not a rotation (||R^T R - I|| = " + std::to_string(orthogonality) +
            ", det R = " + std::to_string(R.determinant()) + ")");
  }
  StampedPose pose;
  pose.T_world_body = SE3::fromMatrix(M);
  return pose;
}

StampedPose parseNclt(const std::string& path, const DataLine& line) {
  const std::vector<std::string> fields = detail::splitFields(line.text, ',');
  detail::checkFieldCount(path, line, fields.size(), {7}, "7 fields 'utime,x,y,z,roll,pitch,yaw'");
  const std::vector<double> v = detail::parseNumbers(path, line, fields);
  StampedPose pose;
  pose.t = v[0] * 1e-6;
  pose.T_world_body = SE3(ncltRotation(v[4], v[5], v[6]), Vector3(v[1], v[2], v[3]));
  return pose;
}

TrajectoryFormat detectFromLine(const std::string& path, const DataLine& line) {
  if (line.text.find(',') != std::string::npos) {
    if (detail::splitFields(line.text, ',').size() == 7) return TrajectoryFormat::kNclt;
  } else {
    const std::vector<std::string> fields = detail::splitFields(line.text);
    if (fields.size() == 12) return TrajectoryFormat::kKitti;
    if (fields.size() == 8 && detail::isNanosecondTime(fields[0])) return TrajectoryFormat::kHelipr;
    if (fields.size() == 8 || fields.size() == 11) return TrajectoryFormat::kTum;
  }
  throw ParseError(path, line.number,
                   "cannot tell the trajectory format (expected 7 comma-separated fields, or 8, "
                   "11 or 12 numbers): '" +
                       line.text + "'");
}

void assignKittiTimes(const std::string& path, const TrajectoryReadOptions& options,
                      Trajectory& trajectory) {
  if (options.kitti_times_path.empty()) {
    for (std::size_t i = 0; i < trajectory.size(); ++i) {
      trajectory[i].t = static_cast<double>(i) * options.kitti_frame_period_s;
    }
    return;
  }
  const std::string& times_path = options.kitti_times_path;
  const std::vector<DataLine> lines = detail::readDataLines(times_path);
  if (lines.size() != trajectory.size()) {
    throw ParseError(times_path, lines.empty() ? 0 : lines.back().number,
                     std::to_string(lines.size()) + " times for " +
                         std::to_string(trajectory.size()) + " poses in " + path);
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> fields = detail::splitFields(lines[i].text);
    detail::checkFieldCount(times_path, lines[i], fields.size(), {1}, "1 time (s)");
    trajectory[i].t = detail::parseNumbers(times_path, lines[i], fields)[0];
    if (i > 0) detail::checkTimeOrder(times_path, lines[i], trajectory[i].t, trajectory[i - 1].t);
  }
}

Trajectory readLines(const std::string& path, const std::vector<DataLine>& lines,
                     TrajectoryFormat format, const TrajectoryReadOptions& options) {
  Trajectory trajectory;
  trajectory.reserve(lines.size());
  for (const DataLine& line : lines) {
    switch (format) {
      case TrajectoryFormat::kTum:
      case TrajectoryFormat::kHelipr:
        trajectory.push_back(
            parseTumLike(path, line, options, format == TrajectoryFormat::kHelipr));
        break;
      case TrajectoryFormat::kKitti:
        trajectory.push_back(parseKitti(path, line));
        break;
      case TrajectoryFormat::kNclt:
        trajectory.push_back(parseNclt(path, line));
        break;
      case TrajectoryFormat::kAuto:
        break;
    }
    detail::checkTranslation(path, line, trajectory.back().T_world_body.translation());
    if (trajectory.size() > 1) {
      detail::checkTimeOrder(path, line, trajectory.back().t, trajectory[trajectory.size() - 2].t);
    }
  }
  if (format == TrajectoryFormat::kKitti) assignKittiTimes(path, options, trajectory);
  return trajectory;
}

}  // namespace

const char* toString(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto:
      return "auto";
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kNclt:
      return "nclt";
    case TrajectoryFormat::kHelipr:
      return "helipr";
  }
  return "unknown";
}

TrajectoryFormat parseTrajectoryFormat(const std::string& name) {
  for (const TrajectoryFormat f :
       {TrajectoryFormat::kAuto, TrajectoryFormat::kTum, TrajectoryFormat::kKitti,
        TrajectoryFormat::kNclt, TrajectoryFormat::kHelipr}) {
    if (name == toString(f)) return f;
  }
  throw InvalidArgument("unknown trajectory format '" + name +
                        "' (expected auto, tum, kitti, nclt or helipr)");
}

void TrajectoryReadOptions::validate() const {
  if (!(kitti_frame_period_s > 0.0)) {
    throw InvalidArgument("TrajectoryReadOptions::kitti_frame_period_s must be > 0, got " +
                          numberForMessage(kitti_frame_period_s));
  }
  if (!(quaternion_tolerance >= 0.0 && quaternion_tolerance < 1.0)) {
    throw InvalidArgument("TrajectoryReadOptions::quaternion_tolerance must be in [0, 1), got " +
                          numberForMessage(quaternion_tolerance));
  }
}

TrajectoryFormat detectTrajectoryFormat(const std::string& path) {
  const std::vector<DataLine> lines = detail::readDataLines(path);
  detail::checkNotEmpty(path, lines);
  return detectFromLine(path, lines.front());
}

Trajectory readTrajectory(const std::string& path, const TrajectoryReadOptions& options,
                          TrajectoryFormat* format_read) {
  options.validate();
  const std::vector<DataLine> lines = detail::readDataLines(path);
  detail::checkNotEmpty(path, lines);
  const TrajectoryFormat format = options.format == TrajectoryFormat::kAuto
                                      ? detectFromLine(path, lines.front())
                                      : options.format;
  if (format_read) *format_read = format;
  // 11 numbers are TUM with the SCR fit columns, or a KITTI row that lost one: say which was
  // assumed when that assumption fails.
  const bool guessed_tum_from_11 = options.format == TrajectoryFormat::kAuto &&
                                   format == TrajectoryFormat::kTum &&
                                   detail::splitFields(lines.front().text).size() == 11;
  try {
    return readLines(path, lines, format, options);
  } catch (const ParseError& e) {
    if (!guessed_tum_from_11) throw;
    // The guess first: a long problem is cut at ParseError's length limit.
    throw ParseError(
        e.file(), e.line(),
        "read as TUM with SCR fit columns, from the 11 numbers of line " +
            std::to_string(lines.front().number) +
            " (a KITTI row has 12: give the format explicitly if it is KITTI): " + e.problem());
  }
}

std::vector<double> timesOf(const Trajectory& trajectory) {
  std::vector<double> times;
  times.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) times.push_back(pose.t);
  return times;
}

}  // namespace lcl::io
