#pragma once
/// @file anchor.hpp
/// The world frame without ground truth: `T_world_odom` (maps the SLAM odometry frame into the
/// SCR world frame) from a few SCR poses that agree with each other.
///
/// Each sample k (SLAM pose `T_odom_body_k`, SCR pose `T_world_body_k`) proposes
/// `T_world_odom_k = T_world_body_k * T_odom_body_k^-1`. Proposal k explains sample j when
/// `T_world_odom_k * T_odom_body_j` is within the tolerances of `T_world_body_j` (distance of
/// the positions, angle of the rotations). The proposal explaining the most samples wins (an
/// exhaustive RANSAC: every sample is tried as the minimal set); its inliers are then fitted
/// by least squares on their positions and rotations (each residual over its tolerance), the
/// samples agreeing with the fit become the inliers and the fit is repeated until they stay;
/// a fit that fewer than the needed samples agree with is not taken. Wrong SCR poses
/// at the start, even a burst of mutually consistent ones, are outvoted when the samples are
/// spread over more frames than a burst lasts (docs/fusion.md).

#include <cstddef>
#include <string>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::frontends {

struct AnchorParams {
  /// SCR poses used for the consensus (each costs one SCR query).
  int num_samples = 8;
  /// Frames between two samples, so that the samples span more than a burst of wrong poses. A
  /// sample is the first frame with an SCR pose from each multiple of this on, at least half
  /// this many frames after the previous sample (each frame tried is one SCR query).
  int sample_spacing_frames = 15;
  /// A sample agrees with a proposal within these (m, rad). Loose: SCR errors are ~1-2 m.
  double translation_tol_m = 3.0;
  double rotation_tol_rad = 0.15;
  /// Fewest agreeing samples (the proposal's own included) to accept; also > half of them.
  int min_inliers = 4;
  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

/// One sample: the same frame seen by SLAM and by SCR.
struct AnchorSample {
  std::size_t frame = 0;
  SE3 T_odom_body;
  SE3 T_world_body;
};

struct AnchorResult {
  bool found = false;
  /// Maps odometry-frame poses into the world frame (valid when found).
  SE3 T_world_odom;
  /// Frames of the samples that agree with T_world_odom.
  std::vector<std::size_t> inlier_frames;
  /// Why no anchor was found, for logs.
  std::string message;
};

/// The consensus of the file comment over `samples`. Never throws for a lack of consensus
/// (found = false); throws InvalidArgument for invalid params.
AnchorResult estimateAnchor(const std::vector<AnchorSample>& samples, const AnchorParams& params);

}  // namespace lcl::frontends
