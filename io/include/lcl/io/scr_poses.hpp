#pragma once
/// @file scr_poses.hpp
/// Poses from a scene-coordinate-regression localizer: TUM columns plus optional fit
/// statistics of its RANSAC/Kabsch pose fit,
///
///     t tx ty tz qx qy qz qw [inlier_ratio inlier_rmse num_points]
///
/// `T_world_body` as in trajectory.hpp; the three extra columns are all present or all absent
/// on a line. Validation as in trajectory.hpp, plus: inlier_ratio in [0, 1], inlier_rmse >= 0
/// (m), num_points a non-negative integer.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lcl/core/se3.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl::io {

/// Quality of one SCR pose fit.
struct ScrFitStats {
  /// Fraction of the points that RANSAC kept as inliers, in [0, 1].
  double inlier_ratio = 0.0;
  /// RMS distance of the inliers' predicted scene coordinates to the fitted pose (m).
  double inlier_rmse = 0.0;
  /// Number of points the fit used.
  std::size_t num_points = 0;
};

/// One SCR pose.
struct ScrObservation {
  /// Time (s).
  double t = 0.0;
  /// Pose of the body in the SCR map's world frame.
  SE3 T_world_body;
  /// Fit statistics, when the producer wrote them.
  std::optional<ScrFitStats> fit;
};

/// Reads an SCR pose file. Throws ParseError `file:line: problem`, lcl::Error if unreadable.
std::vector<ScrObservation> readScrPoses(const std::string& path,
                                         double quaternion_tolerance = 1e-2);

/// Writes `observations` (every number exact, atomically); lines with fit statistics get 11
/// columns, the others 8.
void writeScrPoses(const std::string& path, const std::vector<ScrObservation>& observations);

/// The poses alone, as a trajectory.
Trajectory toTrajectory(const std::vector<ScrObservation>& observations);

}  // namespace lcl::io
