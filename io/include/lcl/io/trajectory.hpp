#pragma once
/// @file trajectory.hpp
/// Timestamped pose sequences and their text formats (docs/formats.md):
///
// clang-format off
/// | format   | one line                                        | time                        |
/// | -------- | ----------------------------------------------- | --------------------------- |
/// | TUM      | `t tx ty tz qx qy qz qw`                        | seconds                     |
/// | KITTI    | 12 numbers, row-major top 3x4 of `T_world_body` | index * period, or a file   |
/// | NCLT     | `utime,x,y,z,roll,pitch,yaw` (comma separated)  | microseconds                |
/// | HeLiPR   | `time_ns x y z qx qy qz qw`                     | integer nanoseconds         |
// clang-format on
///
/// Every pose read is `T_world_body` (maps body points into the world frame of the file).
/// NCLT rotations are `R = Rz(yaw) Ry(pitch) Rx(roll)`. Readers are strict: wrong column
/// count, a token that is not a finite number, a quaternion whose norm is off 1 by more than
/// `quaternion_tolerance`, a timestamp smaller than the previous one or a file with no pose
/// throw `lcl::ParseError` (`file:line: problem`); a file that cannot be opened throws
/// `lcl::Error`. Blank lines and lines starting with `#` are skipped. Quaternions within the
/// tolerance are normalized (PIN-SLAM's TUM files keep only 4 decimals). A coordinate beyond
/// 1e8 m is an error too (corrupt input), and a UTF-8 byte order mark is skipped.
/// Writers write each number exactly (the shortest text that reads back as it) and atomically
/// (atomic_file.hpp).

#include <cstddef>
#include <string>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::io {

/// A pose with its time stamp.
struct StampedPose {
  /// Time (s). For KITTI files without a times file: frame index * `kitti_frame_period_s`.
  double t = 0.0;
  /// Pose of the body in the world frame of the file.
  SE3 T_world_body;
};

/// Poses in file order, timestamps non-decreasing.
using Trajectory = std::vector<StampedPose>;

/// The text formats above. kAuto detects from the first data line (detectTrajectoryFormat).
enum class TrajectoryFormat { kAuto, kTum, kKitti, kNclt, kHelipr };

/// "auto", "tum", "kitti", "nclt", "helipr".
const char* toString(TrajectoryFormat format);
/// Inverse of toString; throws InvalidArgument naming the text and the accepted names.
TrajectoryFormat parseTrajectoryFormat(const std::string& name);

struct TrajectoryReadOptions {
  /// Format of the file; kAuto detects it from the content.
  TrajectoryFormat format = TrajectoryFormat::kAuto;
  /// KITTI only: a file with one time (s) per pose line, e.g. KITTI's `times/00.txt`.
  /// Empty: times are frame index * kitti_frame_period_s.
  std::string kitti_times_path;
  /// KITTI without a times file: seconds between frames (PIN-SLAM's TUM files use 0.1 s).
  double kitti_frame_period_s = 0.1;
  /// Largest accepted | ||q|| - 1 | before normalization (a quaternion rounded to 4 decimals
  /// passes; anything further off is an error, not a rounding).
  double quaternion_tolerance = 1e-2;

  /// Throws InvalidArgument naming the field if a value is out of range.
  void validate() const;
};

/// Detects the format from the first data line of `path`: a comma and 7 fields is NCLT,
/// 12 numbers KITTI, 8 numbers whose first is an integer of at least 16 digits HeLiPR
/// (nanoseconds since the epoch), other 8 (or 11, an SCR file) numbers TUM. Throws
/// ParseError if no rule matches or the file has no data line.
TrajectoryFormat detectTrajectoryFormat(const std::string& path);

/// Reads `path` (see the file comment). A TUM file may carry the 3 SCR fit columns
/// (scr_poses.hpp); they are ignored here. `format_read`, if given, receives the format read
/// (the one detected for kAuto). The file is read once, so `path` may be a pipe.
Trajectory readTrajectory(const std::string& path, const TrajectoryReadOptions& options = {},
                          TrajectoryFormat* format_read = nullptr);

/// Writes `trajectory` in `format` (not kAuto) to `path`, every number exact, atomically.
/// KITTI drops the times (write them separately with writeTimes if needed); HeLiPR rounds
/// them to integer nanoseconds; NCLT to integer microseconds. Throws InvalidArgument for
/// kAuto, lcl::Error if the file cannot be written.
void writeTrajectory(const std::string& path, const Trajectory& trajectory,
                     TrajectoryFormat format);

/// Writes one time per line (s, exact), the layout of KITTI's times files.
void writeTimes(const std::string& path, const Trajectory& trajectory);

/// The timestamps of `trajectory`, in order.
std::vector<double> timesOf(const Trajectory& trajectory);

}  // namespace lcl::io
