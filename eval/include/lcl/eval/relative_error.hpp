#pragma once
/// @file relative_error.hpp
/// The KITTI odometry devkit's relative error (`calcSequenceErrors` of its evaluate_odometry.cpp):
/// from every `step_frames`-th first frame and for every segment length L, the last frame is
/// the first one whose ground-truth path length from the first frame exceeds L; the error is
/// `E = (T_est_first^-1 T_est_last)^-1 (T_gt_first^-1 T_gt_last)`, and the segment contributes
/// `||t(E)|| / L` (translation, fraction of distance) and `angle(R(E)) / L` (rad/m).
/// Segments that run past the end are skipped. Independent of any global alignment.

#include <cstddef>
#include <limits>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::eval {

struct RelativeErrorParams {
  /// Segment lengths (m); the devkit's 100, 200, ..., 800.
  std::vector<double> segment_lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  /// Spacing of the first frames (the devkit's 10).
  std::size_t step_frames = 10;

  /// Throws InvalidArgument if a length is not > 0 or step_frames is 0.
  void validate() const;
};

/// One segment's error.
struct SegmentError {
  std::size_t first_frame = 0;
  double length_m = 0.0;
  /// ||t(E)|| / L (dimensionless; x100 for %).
  double translation_ratio = 0.0;
  /// angle(R(E)) / L (rad/m).
  double rotation_rad_per_m = 0.0;
};

/// Mean over a set of segments, in the units the devkit prints.
struct RelativeErrorSummary {
  /// Mean translation error (% of distance travelled); NaN without segments.
  double translation_percent = std::numeric_limits<double>::quiet_NaN();
  /// Mean rotation error (deg per 100 m); NaN without segments.
  double rotation_deg_per_100m = std::numeric_limits<double>::quiet_NaN();
  /// Number of segments averaged (0: trajectory shorter than every length; the means are NaN,
  /// not a perfect 0).
  std::size_t segments = 0;
};

/// Every segment error of an associated pair of trajectories (same length, pair k is frame k).
/// Throws InvalidArgument if the lengths differ or params are invalid.
std::vector<SegmentError> kittiSegmentErrors(const std::vector<SE3>& T_world_est,
                                             const std::vector<SE3>& T_world_gt,
                                             const RelativeErrorParams& params = {});

/// Mean of the segments whose length is `length_m` (within 1e-9 m), or of all segments if
/// `length_m` is negative (the devkit's pooled average over 100..800 m).
RelativeErrorSummary summarizeSegments(const std::vector<SegmentError>& segments,
                                       double length_m = -1.0);

}  // namespace lcl::eval
