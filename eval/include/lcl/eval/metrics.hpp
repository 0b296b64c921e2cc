#pragma once
/// @file metrics.hpp
/// The paper's metrics of an estimated trajectory against ground truth (docs/metrics.md):
/// ATE and ARE (absolute translation / rotation error after the chosen alignment: mean,
/// median, RMSE, max), KITTI-devkit relative error over 100 m segments and over 100..800 m,
/// and the end-point error. Poses are paired by time (nearest, unique, within a tolerance;
/// io/association.hpp) or, when asked, by row index.

#include <cstddef>
#include <string>

#include "lcl/eval/alignment.hpp"
#include "lcl/eval/error_stats.hpp"
#include "lcl/eval/json.hpp"
#include "lcl/eval/relative_error.hpp"
#include "lcl/io/association.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl::eval {

/// How estimate and ground-truth rows are paired.
enum class Association { kByTime, kByIndex };

/// "time", "index".
const char* toString(Association association);
/// Inverse of toString; throws InvalidArgument naming the text.
Association parseAssociation(const std::string& name);

struct MetricsParams {
  Association association = Association::kByTime;
  /// Tolerance of the pairing by time.
  io::AssociationParams time_association;
  /// Alignment before the absolute errors (kNone for globally referenced estimates).
  Alignment alignment = Alignment::kNone;
  /// Segments of the relative error.
  RelativeErrorParams relative;

  /// Throws InvalidArgument naming the field if a value is out of range.
  void validate() const;
};

/// What computeMetrics measured.
struct Metrics {
  /// Alignment applied, and the transform it found (estimate world -> ground-truth world).
  Alignment alignment = Alignment::kNone;
  SE3 T_gt_est;
  Association association = Association::kByTime;
  std::size_t estimate_poses = 0;
  std::size_t ground_truth_poses = 0;
  /// Pairs measured.
  std::size_t associated_poses = 0;
  /// Absolute translation error (m).
  ErrorStats ate_m;
  /// Absolute rotation error (deg).
  ErrorStats are_deg;
  /// Relative error over 100 m segments only.
  RelativeErrorSummary rpe_100m;
  /// Relative error pooled over all segment lengths (100..800 m by default), as the devkit.
  RelativeErrorSummary rpe_100_800m;
  /// `||t_est - t_gt||` at the last pair, after alignment (m).
  double end_point_error_m = 0.0;
};

/// Pairs, aligns and measures. Throws InvalidArgument if no pair is found (naming the
/// tolerance), if pairing by index is asked for trajectories of different lengths, or if the
/// alignment needs more pairs than there are (se3: 3).
Metrics computeMetrics(const io::Trajectory& estimate, const io::Trajectory& ground_truth,
                       const MetricsParams& params = {});

/// The metrics as a JSON object (units in the key names: `_m`, `_deg`, `_percent`, ...).
JsonObject toJson(const Metrics& metrics);

/// A few lines of plain text for people (the `lcl eval` output).
std::string formatMetrics(const Metrics& metrics);

}  // namespace lcl::eval
