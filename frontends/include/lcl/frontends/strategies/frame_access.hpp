#pragma once
/// @file frame_access.hpp
/// What a strategy sees of the frame stream. Frames are numbered 0, 1, ... in arrival order;
/// frame i's pose variable is `symbols::X(i)`. A strategy decides about frame i only when every
/// frame its windows need has arrived (`newest() >= i + delay`), so centred windows make the
/// decision late; the prior it yields is then an ordinary factor on a past pose.
///
/// The fusion pipeline implements FrameAccess over its own state; tests implement it over a
/// synthetic stream with known answers.

#include <cstddef>
#include <optional>

#include "lcl/core/se3.hpp"
#include "lcl/factors/scr_covariance.hpp"

namespace lcl::frontends {

/// One pose from the SCR localizer: `T_world_body` and, when the producer reported them, the
/// statistics of its fit (files with only the 7 TUM pose columns have none).
struct ScrMeasurement {
  SE3 T_world_body;
  std::optional<ScrFit> fit;
};

/// Read access to the stream and to the smoother's current belief. Indices must be
/// `<= newest()`; implementations throw lcl::InvalidArgument otherwise.
class FrameAccess {
 public:
  virtual ~FrameAccess() = default;

  /// Index of the newest frame received.
  virtual std::size_t newest() const = 0;
  /// SLAM pose `T_odom_body` of frame i (odometry frame, first pose usually the identity).
  virtual const SE3& slamPose(std::size_t i) const = 0;
  /// SCR pose of frame i. The first call for a frame queries the localizer (that is the cost
  /// the sparse strategies save); nullopt when the localizer gave no pose for that frame.
  virtual const std::optional<ScrMeasurement>& scr(std::size_t i) = 0;
  /// Whether scr() may now ask the localizer for every frame in [first, last] not asked yet;
  /// false when the pipeline's SCR query budget cannot pay for them all
  /// (FusionParams::max_query_fraction).
  virtual bool scrAffordable(std::size_t /*first*/, std::size_t /*last*/) const { return true; }
  /// Current fused `T_world_body` of frame i.
  virtual SE3 estimate(std::size_t i) const = 0;
  /// Marginal covariance of frame i's pose in the [omega; v] right tangent (rad², m²).
  /// FusionPipeline answers with the newest frame's marginal for the last 50 frames: in an
  /// odometry chain it bounds theirs from above (a gate stays conservative) at the cost of one
  /// 6x6 inverse per update instead of a solve per query.
  virtual Matrix6 marginalCovariance(std::size_t i) const = 0;
  /// The covariance the pipeline gives the prior made from `scr` ([omega; v], rad², m²).
  virtual Matrix6 scrCovariance(const ScrMeasurement& scr) const = 0;
};

/// RMS position standard deviation of a pose covariance: sqrt(trace of its translation block)
/// (m). The trace does not depend on the frame the translation is expressed in.
double positionSigma(const Matrix6& covariance);

}  // namespace lcl::frontends
