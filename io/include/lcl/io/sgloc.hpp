#pragma once
/// @file sgloc.hpp
/// SGLoc's and LightLoc's test outputs, read as they are (DESIGN.md, "Real outputs"):
///
/// - `pred_t.txt`: one `x y z` per frame, the training-set mean translation subtracted;
/// - `pred_q.txt`: one quaternion `w x y z` per frame (scalar first, unlike TUM);
/// - `NCLT_pose_stats.txt`: line 1 the mean translation `mx my mz` (m), line 2 the std (unused);
/// - no timestamps: row k is frame k of the test sequence's ground truth, so the caller gives
///   the frame times (e.g. `timesOf(readTrajectory(ground_truth))`).
///
/// Frames. Their data loader negates z of every scan point before the network sees it
/// (`p_scan = S p_body`, `S = diag(1, 1, -1)`) and trains it to predict `R_gt S p_body + t_gt`;
/// the RANSAC fit of the predictions to `p_scan` therefore returns `(R, t) ≈ (R_gt, t_gt)`,
/// the ground truth's own `T_world_body`. `S` is a reflection (det -1), not a rigid transform:
/// it belongs to the scan points (sglocScanPoint), never to the poses. The pose extrinsic
/// `T_body_scrBody` is thus the identity for SGLoc/LightLoc on NCLT; it is a parameter for
/// other trainings. Tested in tests/io/trajectory_scr_test.cpp.

#include <string>
#include <vector>

#include "lcl/core/se3.hpp"
#include "lcl/io/scr_poses.hpp"

namespace lcl::io {

/// `S = diag(1, 1, -1)`: how SGLoc/LightLoc turn an NCLT scan point before regression.
Vector3 sglocScanPoint(const Vector3& p_body);

struct SglocFiles {
  std::string pred_t_path;
  std::string pred_q_path;
  /// `NCLT_pose_stats.txt` (or the dataset's equivalent); its first line is added to pred_t.
  std::string pose_stats_path;
  /// Time (s) of every frame, in the order of the rows; as many as rows in the files.
  std::vector<double> frame_times;
  /// Pose of SGLoc's body frame in lcl's body frame; identity for SGLoc on NCLT (see above).
  SE3 T_body_scrBody;
  /// Largest accepted | ||q|| - 1 | before normalization.
  double quaternion_tolerance = 1e-2;
};

/// The SCR observations `T_world_body = (R_q, t + mean) * T_body_scrBody^-1`, without fit
/// statistics. Throws ParseError for malformed rows (3 numbers in pred_t, 4 in pred_q, 3 on
/// the stats' first line), row counts that differ between the files or from frame_times, or
/// frame times going backwards.
std::vector<ScrObservation> readSglocPredictions(const SglocFiles& files);

}  // namespace lcl::io
