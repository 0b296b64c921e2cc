#pragma once
/// @file fusion_pipeline.hpp
/// The paper's method end to end, online and causal (docs/fusion.md). Per frame i:
///  1. a BetweenFactor X(i-1) -> X(i) from the SLAM motion `T_odom_body(i-1)^-1 T_odom_body(i)`;
///  2. the strategy decides about frame `i - delay` (selector, then filters incl. the gate);
///     an accepted SCR pose becomes an ScrPriorFactor (covariance from its fit statistics,
///     robust kernel), a late prior on a past pose;
///  3. loop closures whose frames both exist;
///  4. one IncrementalSmoother::update() with the factors of steps 1-3 of this frame and the
///     priors decided after the previous update, and the removal of retracted priors: a prior
///     is re-checked against the estimate `recheck_after_frames` later and removed (by its
///     FactorId) if its Mahalanobis distance then fails.
/// The world frame comes from the ground-truth first pose (AnchorMode::kGroundTruthFirst, the
/// paper's setup: a tight prior on X(0)) or from a consensus of the first SCR poses
/// (kEstimate, anchor.hpp); frames are buffered until that consensus exists, then replayed.
/// An estimated world frame can be wrong (a burst of self-consistent wrong SCR poses at the
/// start), and a burst can capture the estimate later; RecoveryParams says how a second
/// hypothesis challenges it.
/// The library never prints: progress goes to the logger callback, if set.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/core/robust_kernel.hpp"
#include "lcl/frontends/anchor.hpp"
#include "lcl/frontends/odometry_bias.hpp"
#include "lcl/frontends/strategies/strategy.hpp"

namespace lcl::frontends {

/// Noise of the SLAM relative motion, per frame, over the [omega; v] tangent. The defaults are
/// those of SiMpLE's LiDAR odometry, the SLAM of the shared cases (docs/strategies.md): 0.0014 rad
/// per axis measured (0.0015 taken), and 1.3-5.2 % of the step forward on KITTI 00-07 and
/// DCC_01 (5 % taken).
struct OdometryNoiseParams {
  double rotation_sigma_rad = 0.0015;
  /// Translation sigma per frame, a floor and a part proportional to the step's length
  /// (registration errs in proportion to the motion): odometryTranslationSigma().
  double translation_sigma_m = 0.01;
  double translation_sigma_per_m = 0.05;
  /// A SLAM step between two frames larger than these (m, rad) is a SLAM failure, not motion
  /// (10 m per frame is 360 km/h at 10 Hz): its factor's sigmas become the step itself (at
  /// least these), so that the SCR priors, no longer gated against the broken chain, place the
  /// frames after it. Logged and counted in FusionSummary::odometry_breaks.
  double max_step_m = 10.0;
  double max_step_rad = 1.0;
  void validate() const;
};

/// The translation sigma of one odometry factor whose SLAM step is `step_m` metres:
/// `sqrt(translation_sigma_m^2 + (translation_sigma_per_m * step_m)^2)`.
double odometryTranslationSigma(const OdometryNoiseParams& params, double step_m);

/// `makeRobustKernel(name, parameter)`, or nullptr (a Gaussian factor) for "none"; throws
/// InvalidArgument for an unknown name or a parameter that is not > 0.
RobustKernelPtr makeKernelOrGaussian(const std::string& name, double parameter);

/// How SCR priors are weighted.
struct ScrPriorParams {
  /// Scaled-base covariance for poses with fit statistics (scr_covariance.hpp).
  ScaledCovarianceParams covariance;
  /// Robust kernel on the prior ("none" for a Gaussian prior) and its parameter.
  std::string kernel = "huber";
  double kernel_parameter = 1.345;
  void validate() const;
};

/// How loop closures are weighted. The kernel acts on the loop's whitened residual at the
/// current estimate: Huber (convex) still closes a true loop whose discrepancy after a long
/// drift is many times its stated noise, where a redescending kernel (Cauchy, the library
/// default of LoopClosureFactor) would all but ignore it; a wrong loop pulls with a bounded
/// force. "none" for a Gaussian loop.
struct LoopClosureParams {
  std::string kernel = "huber";
  double kernel_parameter = 1.345;
  void validate() const;
};

enum class AnchorMode {
  kEstimate,          ///< consensus of the first SCR poses (anchor.hpp)
  kGroundTruthFirst,  ///< the ground-truth first pose, tight prior on X(0) (paper setup); a
                      ///< known T_world_odom: T_world_body_first = T_world_odom * T_odom_body(0)
};

struct RetractionParams {
  bool enabled = true;
  /// A prior is re-checked this many frames after it was inserted.
  int recheck_after_frames = 30;
  /// Chi-square quantile (6 dof) of the re-check of `Log(T_est^-1 T_SCR)` under the SCR
  /// covariance alone.
  double quantile = 0.9999;
  void validate() const;
};

/// Beyond the paper: recovery from a wrong world frame (AnchorMode::kEstimate). When the
/// strategy has accepted no SCR pose for `window_frames` frames while rejecting at least half
/// of them (only a dense strategy queries that often), a challenger is started: a second
/// hypothesis with its own smoother and a fresh strategy that joins the stream at the first
/// frame of that rejected run, its world frame the consensus (anchor.hpp) of the SCR samples
/// from there on. Both then follow the stream. An exception of the SCR source passes through
/// to the caller whichever hypothesis asked; any other failure of a challenger (its update
/// throws, or taking over the earlier frames does) drops it, and the current one goes on. The
/// truth recurs after every burst of wrong poses and each burst is a different wrong place, so the
/// hypothesis that accepts more SCR poses over the next `decision_frames` frames is right: the
/// challenger replaces the current one if it accepted more than `win_ratio` times as many plus
/// `win_margin`, and is dropped as soon as the current one has accepted `win_margin` more than it
/// (the stream came back to the current hypothesis), when its consensus agrees with the current
/// estimate, or when it finds none. An open challenge at the end of the stream keeps the current
/// hypothesis. A challenger that wins takes over the earlier priors of the hypothesis it replaces
/// that pass a Mahalanobis gate (`adopt_quantile`) against its estimate, extended back by the
/// odometry: those from before that hypothesis was captured.
struct RecoveryParams {
  bool enabled = true;
  int window_frames = 150;
  int decision_frames = 1200;
  double win_ratio = 3.5;
  int win_margin = 50;
  double adopt_quantile = 0.999;
  /// Throws InvalidArgument naming the parameter and value (frames >= 1, decision_frames >=
  /// window_frames, win_ratio >= 1, win_margin >= 0, 0 < adopt_quantile < 1).
  void validate() const;
};

struct FusionParams {
  OdometryNoiseParams odometry;
  OdometryBiasParams odometry_bias;
  ScrPriorParams scr;
  AnchorMode anchor_mode = AnchorMode::kEstimate;
  AnchorParams anchor;
  /// Sigmas of the X(0) prior in kGroundTruthFirst mode (rad, m).
  double first_pose_sigma_rad = 1e-3;
  double first_pose_sigma_m = 1e-3;
  RetractionParams retraction;
  RecoveryParams recovery;
  LoopClosureParams loops;
  /// The smoother's defaults except relinearize_skip 10 (GTSAM's iSAM2 default): on the dense
  /// cases the same ATE to 5 mm with 38 % fewer instructions (docs/fusion.md; measured with the
  /// previous odometry defaults).
  backend::IncrementalSmootherParams smoother = [] {
    backend::IncrementalSmootherParams p;
    p.relinearize_skip = 10;
    return p;
  }();
  /// SCR query budget (0: none): a frame's SCR pose is requested only while
  /// `FusionSummary::scr_queries + 1 <= max_query_fraction * frames received`, whoever asks
  /// (a strategy, a challenger's too). A selection is made only if its filters' windows are
  /// affordable with it (Filter::scrHalfWindow); one beyond the budget is rejected
  /// ("query_budget") and not passed on to the next frames, or waits for it (the strategy's
  /// ScrRetryParams::defer_frames, config `scr_defer_frames`). The anchor's requests
  /// (AnchorMode::kEstimate; its samples and the frames it tried without an SCR pose, a
  /// challenger's too) are made regardless and count: the others then wait until the frames
  /// have paid for them, so `scr_queries` exceeds `max_query_fraction * frames` only by anchor
  /// requests not yet paid for.
  double max_query_fraction = 0.0;
  /// Frames between two progress messages to the logger.
  int log_every_frames = 1000;
  /// Throws InvalidArgument naming the first bad parameter and its value.
  void validate() const;
  /// The part of validate() for the anchor: `anchor` and the first-pose sigmas.
  void validateAnchor() const;
  /// The part of validate() for max_query_fraction (in [0, 1]).
  void validateQueryBudget() const;
};

/// Returns the SCR pose of a frame (called at most once per frame); nullopt if none. Frames
/// are asked up to the strategy's delay() behind the newest one, and with deferred
/// selections (ScrRetryParams::defer_frames) up to that many frames more: a live caller keeps
/// their scans that long.
using ScrSource = std::function<std::optional<ScrMeasurement>(std::size_t frame)>;
using Logger = std::function<void(const std::string&)>;
/// Makes the strategy in its initial state: a challenger (RecoveryParams) needs its own.
using StrategyFactory = std::function<Strategy()>;

struct FusionSummary {
  std::size_t frames = 0;
  /// Frames whose SCR pose was requested (anchor samples included).
  std::size_t scr_queries = 0;
  /// Of those, the frames the source had no valid pose for (an SCR file at a lower rate than
  /// the LiDAR: a selection is then retried on the next frames, strategy.hpp).
  std::size_t scr_queries_without_pose = 0;
  std::size_t scr_priors_inserted = 0;
  std::size_t scr_priors_retracted = 0;
  /// Candidates rejected, by filter name ("query_budget": selections, or their retries, beyond
  /// FusionParams::max_query_fraction; "no_scr_pose": frames tried without an SCR pose, a
  /// selection's retries on the next frames included).
  std::vector<std::pair<std::string, std::size_t>> rejections;
  std::size_t loop_closures = 0;
  /// Frames whose SLAM step from the previous frame exceeded the odometry's max_step_m or
  /// max_step_rad (its factor was loosened).
  std::vector<std::size_t> odometry_breaks;
  /// Loop closures never applied: a frame they name did not arrive before finish().
  std::size_t loop_closures_unused = 0;
  /// Loop closures dropped because the smoother's update that took them threw.
  std::size_t loop_closures_rejected = 0;
  /// Frames whose SCR prior is in the graph at the end (inserted and not retracted).
  std::vector<std::size_t> prior_frames;
  /// T_world_odom used (estimated or from the ground truth).
  SE3 T_world_odom;
  /// Odometry translation bias removed at the end (m per frame; zero unless estimated) and the
  /// number of windows it was measured on (odometry_bias.hpp).
  Vector3 odometry_bias = Vector3::Zero();
  std::size_t odometry_bias_windows = 0;
  /// Challengers started (RecoveryParams) and the frames at which one replaced the current
  /// hypothesis. After a replacement the counts of priors and rejections are the winner's:
  /// its own from the frame it joined at, plus the earlier priors it took over; the SCR
  /// queries are those of every hypothesis.
  std::size_t challenges = 0;
  std::vector<std::size_t> recoveries;
  /// Wall time spent in addFrame / finish for each frame (ms), in frame order.
  std::vector<double> frame_ms;
  double total_s = 0.0;
};

struct FusionResult {
  /// Fused T_world_body of every frame.
  std::vector<SE3> T_world_body;
  FusionSummary summary;
};

class FusionPipeline {
 public:
  /// `T_world_body_first`: required for kGroundTruthFirst (the ground truth of frame 0).
  /// Throws InvalidArgument for invalid params or a missing first pose.
  FusionPipeline(const FusionParams& params, StrategyFactory make_strategy, ScrSource scr_source,
                 std::optional<SE3> T_world_body_first = std::nullopt);
  /// The same with one strategy instance: no recovery (a challenger needs a strategy of its
  /// own), whatever params.recovery says.
  FusionPipeline(const FusionParams& params, Strategy strategy, ScrSource scr_source,
                 std::optional<SE3> T_world_body_first = std::nullopt);
  ~FusionPipeline();
  FusionPipeline(FusionPipeline&&) noexcept;
  FusionPipeline& operator=(FusionPipeline&&) noexcept;

  void setLogger(Logger logger);
  /// Loop closure `T_i_j` between frames i and j (information over [omega; v]), applied with
  /// the update of the later frame, or with the next update if both frames are already in;
  /// a loop naming a frame that never arrives is counted in `loop_closures_unused` and logged
  /// by finish(). Throws InvalidArgument (nothing added) if i == j, the pose is not finite, or
  /// the information is not finite, symmetric and positive definite.
  void addLoopClosure(std::size_t i, std::size_t j, const SE3& T_i_j, const Matrix6& information);
  /// Frame `newest + 1` with its SLAM pose `T_odom_body`. Throws InvalidArgument (nothing added)
  /// for a pose that is not finite. If the smoother's update throws, the exception passes
  /// through with the smoother as before it: the loop closures of that update are dropped
  /// (`loop_closures_rejected`, logged), and its frames and SCR priors stay queued and go in
  /// with the next addFrame or finish(). If the ScrSource throws, the exception passes through
  /// too: the frame is in, the source is asked for that frame's pose again when it is next
  /// needed, and the strategy decision that asked is lost.
  void addFrame(const SE3& T_odom_body);
  /// Decides the frames still pending, applies the last factors and returns the result.
  /// Throws lcl::Error if no anchor could be established over the whole stream.
  FusionResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcl::frontends
