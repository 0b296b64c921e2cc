#include "lcl/io/sgloc.hpp"

#include "lcl/core/exceptions.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

using detail::DataLine;

std::vector<double> parseRow(const std::string& path, const DataLine& line, std::size_t count,
                             const char* layout) {
  const std::vector<std::string> fields = detail::splitFields(line.text);
  detail::checkFieldCount(path, line, fields.size(), {count}, layout);
  return detail::parseNumbers(path, line, fields);
}

void checkRowCount(const std::string& path, const std::vector<DataLine>& lines,
                   std::size_t expected, const char* what) {
  if (lines.size() != expected) {
    throw ParseError(path, lines.empty() ? 0 : lines.back().number,
                     std::to_string(lines.size()) + " rows, expected " + std::to_string(expected) +
                         " (" + what + ")");
  }
}

}  // namespace

Vector3 sglocScanPoint(const Vector3& p_body) {
  return Vector3(p_body.x(), p_body.y(), -p_body.z());
}

std::vector<ScrObservation> readSglocPredictions(const SglocFiles& files) {
  const std::vector<DataLine> stats = detail::readDataLines(files.pose_stats_path);
  detail::checkNotEmpty(files.pose_stats_path, stats);
  const std::vector<double> mean = parseRow(files.pose_stats_path, stats[0], 3, "mean 'x y z'");

  const std::vector<DataLine> t_lines = detail::readDataLines(files.pred_t_path);
  const std::vector<DataLine> q_lines = detail::readDataLines(files.pred_q_path);
  detail::checkNotEmpty(files.pred_t_path, t_lines);
  checkRowCount(files.pred_t_path, t_lines, files.frame_times.size(), "one per frame time");
  checkRowCount(files.pred_q_path, q_lines, t_lines.size(), "one per row of pred_t");

  const SE3 T_scrBody_body = files.T_body_scrBody.inverse();
  std::vector<ScrObservation> observations(t_lines.size());
  for (std::size_t k = 0; k < t_lines.size(); ++k) {
    const std::vector<double> t = parseRow(files.pred_t_path, t_lines[k], 3, "'x y z'");
    const std::vector<double> q = parseRow(files.pred_q_path, q_lines[k], 4, "'w x y z'");
    const SO3 R = detail::rotationFromQuaternion(files.pred_q_path, q_lines[k], q[0], q[1], q[2],
                                                 q[3], files.quaternion_tolerance);
    const Vector3 t_world(t[0] + mean[0], t[1] + mean[1], t[2] + mean[2]);
    observations[k].t = files.frame_times[k];
    if (k > 0 && !(files.frame_times[k] >= files.frame_times[k - 1])) {
      throw ParseError(files.pred_t_path, t_lines[k].number,
                       "frame time " + std::to_string(files.frame_times[k]) + " goes backwards");
    }
    observations[k].T_world_body = SE3(R, t_world) * T_scrBody_body;
  }
  return observations;
}

}  // namespace lcl::io
