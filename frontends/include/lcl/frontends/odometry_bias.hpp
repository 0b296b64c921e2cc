#pragma once
/// @file odometry_bias.hpp
/// Beyond the paper: online calibration of a constant translation bias of the SLAM odometry.
///
/// A LiDAR odometry often errs alike on every frame (a scale error, a vertical creep): SiMpLE on
/// MulRan DCC_01 moves 0.019 m per frame too short forward and 0.024 m per frame too high. While
/// SCR priors come in, the fused trajectory absorbs that; through a long run of rejected SCR
/// poses (a burst of wrong ones) the estimate is odometry alone and the bias accumulates. The
/// estimator measures the bias where priors constrain the estimate and the pipeline removes it
/// from every later odometry factor.
///
/// Every `window_frames` frames it looks at the window of `window_frames` frames that ended
/// `window_frames` frames before the newest one. If at least `min_prior_fraction` of its frames
/// have an SCR prior, it fits, by least squares over those frames, the SCR positions to the
/// positions the odometry predicts from the window's first frame (oriented by the estimate
/// there) with the bias `b` removed from every motion: `p_scr(k) = p_0 + D_k - M_k b`, `D_k` the
/// odometry displacement, `M_k` the sum of the world rotations of the bodies the motions are
/// expressed in. The SCR poses, not the fused ones, are the reference: the fused trajectory
/// absorbs only part of a bias, so measuring against it would underestimate. The running
/// estimate moves towards the window's `b` by `smoothing`. Only the translation is corrected:
/// `corrected(T) = (R, t - bias)`.

#include <cstddef>
#include <vector>

#include "lcl/core/se3.hpp"
#include "lcl/frontends/strategies/frame_access.hpp"

namespace lcl::frontends {

struct OdometryBiasParams {
  /// Length (and spacing) of the windows the bias is measured on, frames; 0 turns it off.
  int window_frames = 0;
  /// A window is used only if this fraction of its frames have an SCR prior, in (0, 1].
  double min_prior_fraction = 0.3;
  /// Weight of the newest window's bias in the running estimate, in (0, 1].
  double smoothing = 0.2;
  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

class OdometryBiasEstimator {
 public:
  explicit OdometryBiasEstimator(const OdometryBiasParams& params);

  bool enabled() const { return params_.window_frames > 0; }
  /// Call once frame `frames.newest()` is in the smoother; `has_prior[k]` tells whether frame k
  /// has an SCR prior in it (its SCR pose is then read, already queried).
  void observe(FrameAccess& frames, const std::vector<bool>& has_prior);
  /// The SLAM motion `T_prev_curr` with the current bias removed from its translation.
  SE3 corrected(const SE3& T_prev_curr) const;
  /// Current bias (m per frame, body frame of the earlier pose).
  const Vector3& bias() const { return bias_; }
  /// Windows that met `min_prior_fraction` so far.
  std::size_t windowsUsed() const { return windows_used_; }

 private:
  OdometryBiasParams params_;
  Vector3 bias_ = Vector3::Zero();
  std::size_t windows_used_ = 0;
};

}  // namespace lcl::frontends
