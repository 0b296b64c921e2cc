#pragma once
// Reading a trajectory named on the command line, with its format and, for KITTI, a times file.

#include <string>

#include "lcl/io/trajectory.hpp"

namespace lcl::apps {

struct LoadedTrajectory {
  io::Trajectory poses;
  /// False for a KITTI file read without a times file: its times are frame index * 0.1 s.
  bool has_real_times = true;
};

/// Reads `path` in `format` ("auto" detects it); `times` is a KITTI times file or empty.
/// Throws InvalidArgument if `times` is given for a file that is not KITTI (`option` names the
/// command-line option in the message).
LoadedTrajectory loadTrajectory(const std::string& path, const std::string& format,
                                const std::string& times, const std::string& option);

}  // namespace lcl::apps
