#pragma once
/// @file fusion_hypothesis.hpp
/// Internal to FusionPipeline: one hypothesis of the world frame, with its own smoother and
/// strategy, fed the frames and loop closures of the stream (fusion_pipeline.hpp has the
/// per-frame steps). The pipeline keeps one, and a second while a challenge is open
/// (RecoveryParams); both read the SCR poses through one ScrCache, so the user's source is
/// asked once per frame.

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "lcl/frontends/fusion_pipeline.hpp"

namespace lcl::frontends::detail {

/// The SCR poses asked for so far, each frame's asked at most once. A pose that is not finite
/// or whose fit statistics are out of range counts as none (a localizer's failure, logged).
/// With a budget (`max_query_fraction` > 0), a frame not asked yet is asked only while
/// `queries + 1 <= max_query_fraction * frames received`; otherwise get() answers none and
/// the frame may be asked later.
class ScrCache {
 public:
  ScrCache(ScrSource source, const Logger* logger, double max_query_fraction = 0.0);
  void addFrame() { slots_.emplace_back(); }
  /// `overdraw`: asks the source even beyond the budget (the anchor's samples).
  const std::optional<ScrMeasurement>& get(std::size_t i, bool overdraw = false);
  /// Whether get() may now ask the source for every frame in [first, last] not asked yet.
  bool affordable(std::size_t first, std::size_t last) const;
  std::size_t queries() const { return queries_; }
  /// Whether the source threw since the last call (the exception passed through get()).
  bool takeSourceFailure() { return std::exchange(source_failed_, false); }
  std::size_t queriesWithoutPose() const { return without_pose_; }

 private:
  struct Slot {
    bool queried = false;
    std::optional<ScrMeasurement> measurement;
  };
  ScrSource source_;
  const Logger* logger_;
  std::vector<Slot> slots_;
  double max_query_fraction_;
  std::size_t queries_ = 0;
  std::size_t without_pose_ = 0;
  bool source_failed_ = false;
};

struct PendingLoop {
  std::size_t i, j;
  SE3 T_i_j;
  NoiseModel noise;
};

/// An SCR prior in the smoother, kept until its re-check.
struct PriorRecord {
  std::size_t frame = 0;
  std::size_t inserted_at = 0;  // newest frame when it was decided
  SE3 T_world_body;
  Matrix6 covariance;
  std::optional<backend::FactorId> id;  // known after the update that adds it
};

struct Hypothesis final : FrameAccess {
  /// `frames_before` (a challenger's: the SLAM poses of the frames before it joined the
  /// stream) never enter the smoother: the world frame is estimated from the SCR samples after
  /// them, the strategy decides from there on, and their estimates follow the odometry back
  /// from the first frame in the smoother. `log_prefix` starts each of its log lines.
  Hypothesis(const FusionParams& params, Strategy strategy, ScrCache& scr_cache,
             std::optional<SE3> T_world_body_first, const Logger* logger,
             std::vector<SE3> frames_before = {}, std::string log_prefix = "");

  /// The next frame's SLAM pose (finite). If the smoother's update throws, the exception
  /// passes through with the smoother as before it; the frame goes in with the next call.
  void addFrame(const SE3& T_odom_body);
  void addLoop(const PendingLoop& loop) { loops.push_back(loop); }
  /// Decides the frames still pending and applies the last factors; `frame_ms` is not filled.
  FusionResult finish();
  /// After this hypothesis replaced `previous` (a challenger that joined late): the frames
  /// before start_frame enter the smoother, in chunks going back in time, and each SCR prior
  /// `previous` held on them is taken over if it passes a Mahalanobis gate (chi-square 6 dof,
  /// `gate_quantile`) against this hypothesis's estimate, extended back from start_frame by
  /// the odometry. The previous hypothesis was right before it was captured, so its priors
  /// from then are kept, and those it took from the burst that captured it are not. `loops`:
  /// the loop closures left out when this hypothesis joined. Returns the priors taken over.
  std::size_t adoptEarlierPriors(const Hypothesis& previous, double gate_quantile,
                                 const std::vector<PendingLoop>& loops_before_start);
  /// Throws lcl::Error saying why no anchor was found (call when !anchored at the end).
  [[noreturn]] void throwNoAnchor() const;

  // --- FrameAccess -------------------------------------------------------------------------
  std::size_t newest() const override { return processed - 1; }
  const SE3& slamPose(std::size_t i) const override;
  const std::optional<ScrMeasurement>& scr(std::size_t i) override;
  bool scrAffordable(std::size_t first, std::size_t last) const override;
  SE3 estimate(std::size_t i) const override;
  Matrix6 marginalCovariance(std::size_t i) const override;
  Matrix6 scrCovariance(const ScrMeasurement& m) const override;

  // --- what a challenge looks at -----------------------------------------------------------
  /// Frames of the SCR poses the strategy accepted, sorted (anchor inliers not included).
  std::vector<std::size_t> accepted_frames;
  /// Frame of the newest accepted decision, or of the anchor when none.
  std::size_t last_accepted_frame = 0;
  /// Frames of the decisions that rejected an SCR pose, sorted (a deferred selection is
  /// decided after later frames).
  std::vector<std::size_t> rejected_frames;

  FusionParams params;
  Strategy strategy;
  ScrCache& scr_cache;
  std::optional<SE3> T_world_body_first;
  const Logger* logger;
  std::size_t start_frame;  // the first frame in the smoother
  std::size_t joined_at;    // the first frame given forward (0 unless a challenger)
  std::string log_prefix;
  backend::IncrementalSmoother smoother;
  ScrCovarianceModel covariance_model;
  RobustKernelPtr scr_kernel;
  RobustKernelPtr loop_kernel;
  OdometryBiasEstimator odometry_bias;
  Matrix6 fixed_scr_covariance;
  double retract_threshold;

  std::vector<SE3> slam;
  std::vector<bool> has_prior;
  std::size_t processed = 0;    // frames whose strategy step ran (or began)
  std::size_t in_smoother = 0;  // frames whose factors are in the smoother
  bool anchored = false;
  std::vector<AnchorSample> anchor_samples;
  std::size_t anchor_samples_taken = 0;  // over the run, the slid-out ones included
  std::size_t anchor_windows_failed = 0;
  bool anchor_sample_due = false;
  std::unordered_set<std::size_t> anchor_inliers;
  std::size_t gauge_frame = 0;  // the first anchor inlier: where the loose gauge prior sits

  std::vector<FactorPtr> pending_factors;
  std::vector<std::size_t> pending_records;  // index into records per pending prior factor
  std::vector<backend::FactorId> pending_removals;
  std::deque<PriorRecord> records;
  std::size_t records_offset = 0;  // records popped from the front so far
  std::vector<PendingLoop> loops;
  std::vector<PendingLoop> loops_in_flight;  // taken from `loops` for the update being made
  bool replay_due = false;  // anchored, the buffered frames not yet in the smoother
  std::map<std::string, std::size_t> rejections;
  FusionSummary summary;
  mutable std::optional<Matrix6> newest_marginal;  // reset by every update

 private:
  void checkIndex(std::size_t i, std::size_t limit) const;
  void log(const std::string& message) const;
  void queuePrior(std::size_t frame, const ScrMeasurement& m);
  void tryAnchor();
  void addReadyLoops(std::size_t i, std::vector<FactorPtr>& factors);
  void flushUpdate(std::vector<FactorPtr> extra, const Values& values);
  void handle(const StrategyDecision& decision);
  void recheckPriors();
  bool isBreak(const SE3& T_step) const;
  /// `record`: log a break and list it in the summary (not for frames added back).
  NoiseModel odometryNoiseOfStep(std::size_t i, const SE3& T_step, bool record = true);
  void frameFactors(std::size_t i, bool chained, std::vector<FactorPtr>& factors, Values& values);
  void afterUpdate(std::size_t i);
  void processFrame(std::size_t i);
  void catchUp();
  void replayBuffered();
};

}  // namespace lcl::frontends::detail
