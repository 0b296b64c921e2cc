#include "trajectory_input.hpp"

#include <algorithm>
#include <cstdio>

#include "lcl/core/exceptions.hpp"

namespace lcl::apps {

LoadedTrajectory loadTrajectory(const std::string& path, const std::string& format,
                                const std::string& times, const std::string& option) {
  io::TrajectoryReadOptions options;
  options.format = io::parseTrajectoryFormat(format);
  options.kitti_times_path = times;
  LoadedTrajectory loaded;
  io::TrajectoryFormat format_read = options.format;
  loaded.poses = io::readTrajectory(path, options, &format_read);  // read once: pipes work
  if (!times.empty() && format_read != io::TrajectoryFormat::kKitti) {
    throw InvalidArgument(option + " applies to KITTI pose files only; '" + path + "' is " +
                          io::toString(format_read));
  }
  loaded.has_real_times = format_read != io::TrajectoryFormat::kKitti || !times.empty();
  return loaded;
}

namespace {

std::string timeSpan(const io::Trajectory& poses) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.6f..%.6f s", poses.front().t, poses.back().t);
  return text;
}

}  // namespace

void requireTimeOverlap(const io::Trajectory& estimate, const std::string& estimate_path,
                        const io::Trajectory& ground_truth, const std::string& ground_truth_path,
                        const io::AssociationParams& params, const std::string& tolerance_option,
                        const std::string& command) {
  if (estimate.empty() || ground_truth.empty()) return;  // the readers reject empty files
  const std::size_t pairs =
      io::associateByTime(io::timesOf(estimate), io::timesOf(ground_truth), params).size();
  const std::string spans = " (its times " + timeSpan(ground_truth) + ", theirs " +
                            timeSpan(estimate) + "): are they stamped on the same time base? (" +
                            tolerance_option + " widens the tolerance)";
  if (pairs == 0) {
    throw InvalidArgument(ground_truth_path + ": no pose within " +
                          numberForMessage(params.max_time_difference_s) + " s of a pose of " +
                          estimate_path + spans);
  }
  const std::size_t fewer_poses = std::min(estimate.size(), ground_truth.size());
  if (2 * pairs >= fewer_poses) return;
  std::fprintf(stderr, "lcl %s: %s: only %zu of the %zu poses of the shorter file pair with %s%s\n",
               command.c_str(), ground_truth_path.c_str(), pairs, fewer_poses,
               estimate_path.c_str(), spans.c_str());
}

}  // namespace lcl::apps
