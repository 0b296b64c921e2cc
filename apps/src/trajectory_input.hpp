#pragma once
// Reading a trajectory named on the command line, with its format and, for KITTI, a times file.

#include <string>

#include "lcl/io/association.hpp"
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

/// Throws InvalidArgument naming both files and their time spans unless some pose of
/// `ground_truth` lies within `params.max_time_difference_s` of a pose of `estimate`: checked
/// before a long run, so that a ground truth on another time base fails at once. The message
/// names `tolerance_option`, the option that widens the tolerance. When fewer than half of the
/// shorter file's poses pair, a note on stderr (prefixed "lcl `command`:") says so: the metrics
/// are then over a few chance pairs.
void requireTimeOverlap(const io::Trajectory& estimate, const std::string& estimate_path,
                        const io::Trajectory& ground_truth, const std::string& ground_truth_path,
                        const io::AssociationParams& params, const std::string& tolerance_option,
                        const std::string& command);

}  // namespace lcl::apps
