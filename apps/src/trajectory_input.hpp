#pragma once
// Reading a trajectory named on the command line, with its format and, for KITTI, a times file.

#include <string>
#include <vector>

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

/// The poses of a file whose times lie in [begin, end], and how many its mean rate over its own
/// span puts there: far fewer inside than expected means the file's poses gather elsewhere, as
/// when it shares only a few stamps with the other file and runs on another clock.
struct PosesInSpan {
  std::size_t inside = 0;
  double expected = 0.0;
  bool fewerThanHalfExpected() const { return 2.0 * static_cast<double>(inside) < expected; }
};
PosesInSpan posesInSpan(const std::vector<double>& times, double begin, double end);

/// Throws InvalidArgument naming both files and their time spans unless some pose of
/// `ground_truth` lies within `params.max_time_difference_s` of a pose of `estimate`: checked
/// before a long run, so that a ground truth on another time base fails at once. The message
/// names `tolerance_option`, the option that widens the tolerance. A note on stderr (prefixed
/// "lcl `command`:") says when the metrics may be over a few chance pairs: fewer than half of
/// either file's poses in the time span both cover pair, or either file has fewer than half of
/// the poses there that its rate would put (posesInSpan).
void requireTimeOverlap(const io::Trajectory& estimate, const std::string& estimate_path,
                        const io::Trajectory& ground_truth, const std::string& ground_truth_path,
                        const io::AssociationParams& params, const std::string& tolerance_option,
                        const std::string& command);

}  // namespace lcl::apps
