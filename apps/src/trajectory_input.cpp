#include "trajectory_input.hpp"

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

}  // namespace lcl::apps
