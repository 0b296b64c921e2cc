#include "trajectory_input.hpp"

#include "lcl/core/exceptions.hpp"

namespace lcl::apps {

LoadedTrajectory loadTrajectory(const std::string& path, const std::string& format,
                                const std::string& times, const std::string& option) {
  io::TrajectoryReadOptions options;
  options.format = io::parseTrajectoryFormat(format);
  options.kitti_times_path = times;
  if (options.format == io::TrajectoryFormat::kAuto) {
    options.format = io::detectTrajectoryFormat(path);
  }
  if (!times.empty() && options.format != io::TrajectoryFormat::kKitti) {
    throw InvalidArgument(option + " applies to KITTI pose files only; '" + path + "' is " +
                          io::toString(options.format));
  }
  LoadedTrajectory loaded;
  loaded.poses = io::readTrajectory(path, options);
  loaded.has_real_times = options.format != io::TrajectoryFormat::kKitti || !times.empty();
  return loaded;
}

}  // namespace lcl::apps
