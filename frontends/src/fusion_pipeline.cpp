#include "lcl/frontends/fusion_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <unordered_set>

#include "lcl/core/exceptions.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/loop_closure_factor.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/factors/scr_prior_factor.hpp"

namespace lcl::frontends {

using backend::FactorId;
using symbols::X;

namespace {

using Clock = std::chrono::steady_clock;

NoiseModel poseNoise(double sigma_rad, double sigma_m) {
  Vector6 sigmas;
  sigmas << Vector3::Constant(sigma_rad), Vector3::Constant(sigma_m);
  return NoiseModel::Diagonal(sigmas);
}

/// An SCR prior in the smoother, kept until its re-check.
struct PriorRecord {
  std::size_t frame = 0;
  std::size_t inserted_at = 0;  // newest frame when it was decided
  SE3 T_world_body;
  Matrix6 covariance;
  std::optional<FactorId> id;  // known after the update that adds it
};

struct PendingLoop {
  std::size_t i, j;
  SE3 T_i_j;
  NoiseModel noise;
};

}  // namespace

struct FusionPipeline::Impl final : FrameAccess {
  FusionParams params;
  Strategy strategy;
  ScrSource scr_source;
  std::optional<SE3> T_world_body_first;
  Logger logger;
  backend::IncrementalSmoother smoother;
  ScrCovarianceModel covariance_model;
  RobustKernelPtr scr_kernel;
  RobustKernelPtr loop_kernel;
  OdometryBiasEstimator odometry_bias;
  Matrix6 fixed_scr_covariance;

  struct ScrSlot {
    bool queried = false;
    std::optional<ScrMeasurement> measurement;
  };
  std::vector<SE3> slam;
  std::vector<ScrSlot> scr_slots;
  std::vector<bool> has_prior;
  std::size_t processed = 0;
  bool anchored = false;
  std::vector<AnchorSample> anchor_samples;
  std::size_t anchor_samples_taken = 0;  // over the run, the slid-out ones included
  bool anchor_sample_due = false;
  std::unordered_set<std::size_t> anchor_inliers;
  std::size_t gauge_frame = 0;  // the first anchor inlier: where the loose gauge prior sits

  std::vector<FactorPtr> pending_factors;
  std::vector<std::size_t> pending_records;  // index into records per pending prior factor
  std::vector<FactorId> pending_removals;
  std::deque<PriorRecord> records;
  std::size_t records_offset = 0;  // records popped from the front so far
  std::vector<PendingLoop> loops;
  std::vector<PendingLoop> loops_in_flight;  // taken from `loops` for the update being made
  bool replay_due = false;  // anchored, the buffered frames not yet in the smoother
  std::map<std::string, std::size_t> rejections;
  FusionSummary summary;

  Impl(const FusionParams& p, Strategy s, ScrSource source, std::optional<SE3> first)
      : params(p),
        strategy(std::move(s)),
        scr_source(std::move(source)),
        T_world_body_first(first),
        smoother((p.validate(), p.smoother)),
        covariance_model(ScrCovarianceModel::ScaledBase(p.scr.covariance)),
        scr_kernel(makeKernelOrGaussian(p.scr.kernel, p.scr.kernel_parameter)),
        loop_kernel(makeKernelOrGaussian(p.loops.kernel, p.loops.kernel_parameter)),
        odometry_bias(p.odometry_bias) {
    if (!scr_source) throw InvalidArgument("FusionPipeline: scr_source is empty");
    if (params.anchor_mode == AnchorMode::kGroundTruthFirst && !T_world_body_first) {
      throw InvalidArgument("FusionPipeline: anchor mode gt-first needs the first GT pose");
    }
    Vector6 variances;
    variances << Vector3::Constant(std::pow(p.scr.covariance.base_sigma_rotation, 2)),
        Vector3::Constant(std::pow(p.scr.covariance.base_sigma_translation, 2));
    fixed_scr_covariance = variances.asDiagonal();
  }

  // --- FrameAccess -------------------------------------------------------------------------
  void checkIndex(std::size_t i, std::size_t limit) const {
    if (i >= limit) {
      throw InvalidArgument("frame " + std::to_string(i) + " not available (have " +
                            std::to_string(limit) + ")");
    }
  }
  std::size_t newest() const override { return processed - 1; }
  const SE3& slamPose(std::size_t i) const override {
    checkIndex(i, slam.size());
    return slam[i];
  }
  const std::optional<ScrMeasurement>& scr(std::size_t i) override {
    checkIndex(i, slam.size());
    ScrSlot& slot = scr_slots[i];
    if (!slot.queried) {
      slot.queried = true;
      slot.measurement = scr_source(i);
      ++summary.scr_queries;
      if (slot.measurement) dropIfInvalid(i, slot.measurement);
      if (!slot.measurement) ++summary.scr_queries_without_pose;
    }
    return slot.measurement;
  }
  SE3 estimate(std::size_t i) const override {
    checkIndex(i, processed);
    return smoother.estimate<SE3>(X(i));
  }
  /// Frames this close to the newest one use the newest frame's marginal: in an odometry
  /// chain it bounds theirs from above (the gate stays conservative) and costs one 6x6 inverse
  /// per update instead of a solve along the elimination tree per query.
  static constexpr std::size_t kNewestMarginalProxyFrames = 50;
  Matrix6 marginalCovariance(std::size_t i) const override {
    checkIndex(i, processed);
    if (i + kNewestMarginalProxyFrames < processed) return smoother.marginalCovariance(X(i));
    if (!newest_marginal) newest_marginal = smoother.marginalCovariance(X(processed - 1));
    return *newest_marginal;
  }
  mutable std::optional<Matrix6> newest_marginal;  // reset by every update
  Matrix6 scrCovariance(const ScrMeasurement& m) const override {
    return m.fit ? covariance_model.covariance(m.T_world_body, *m.fit) : fixed_scr_covariance;
  }

  /// A localizer's failure, not a reason to stop: an SCR pose that is not finite, or fit
  /// statistics out of range, count as no pose for frame i.
  void dropIfInvalid(std::size_t i, std::optional<ScrMeasurement>& measurement) const {
    const ScrMeasurement& m = *measurement;
    std::string problem;
    if (!isFinite(Value(m.T_world_body))) problem = "the pose is not finite";
    if (problem.empty() && m.fit) {
      try {
        m.fit->validate();
      } catch (const InvalidArgument& e) {
        problem = e.what();
      }
    }
    if (problem.empty()) return;
    log("frame " + std::to_string(i) + ": SCR measurement ignored: " + problem);
    measurement.reset();
  }

  // --- steps -------------------------------------------------------------------------------
  void log(const std::string& message) const {
    if (logger) logger(message);
  }

  void queuePrior(std::size_t frame, const ScrMeasurement& m) {
    if (has_prior[frame]) return;
    has_prior[frame] = true;
    FactorPtr factor;
    if (m.fit) {
      factor = std::make_shared<ScrPriorFactor>(X(frame), m.T_world_body, *m.fit, covariance_model,
                                                scr_kernel);
    } else {
      NoiseModel noise = NoiseModel::FromCovariance(fixed_scr_covariance);
      if (scr_kernel) noise = noise.withKernel(scr_kernel);
      factor = std::make_shared<PriorFactor>(X(frame), m.T_world_body, noise);
    }
    pending_factors.push_back(std::move(factor));
    records.push_back({frame, std::max(frame, processed == 0 ? 0 : processed - 1), m.T_world_body,
                       scrCovariance(m), std::nullopt});
    pending_records.push_back(records_offset + records.size() - 1);
    ++summary.scr_priors_inserted;
  }

  void tryAnchor() {
    const std::size_t i = slam.size() - 1;
    if (params.anchor_mode == AnchorMode::kGroundTruthFirst) {
      summary.T_world_odom = *T_world_body_first * slam[0].inverse();
      anchored = true;
      return;
    }
    if (i > 0 && !anchor_samples.empty() && isBreak(slam[i - 1].between(slam[i]))) {
      // The odometry frame moved: samples before the break propose another T_world_odom.
      log("anchor: odometry break at frame " + std::to_string(i) + "; the " +
          std::to_string(anchor_samples.size()) + " SCR samples before it are dropped");
      anchor_samples.clear();
    }
    // A sample is due every sample_spacing_frames; it is the first frame from there with an
    // SCR pose (SCR files often skip frames), at least half that many frames after the last one.
    const auto spacing = static_cast<std::size_t>(params.anchor.sample_spacing_frames);
    if (i % spacing == 0) anchor_sample_due = true;
    if (!anchor_sample_due) return;
    if (!anchor_samples.empty() && 2 * (i - anchor_samples.back().frame) < spacing) return;
    const std::optional<ScrMeasurement>& m = scr(i);
    if (!m) return;
    anchor_sample_due = false;
    anchor_samples.push_back({i, slam[i], m->T_world_body});
    ++anchor_samples_taken;
    if (anchor_samples.size() < static_cast<std::size_t>(params.anchor.num_samples)) return;
    const AnchorResult result = estimateAnchor(anchor_samples, params.anchor);
    if (!result.found) {
      log("anchor: " + result.message + "; sliding the sample window");
      anchor_samples.erase(anchor_samples.begin());
      return;
    }
    summary.T_world_odom = result.T_world_odom;
    anchor_inliers.insert(result.inlier_frames.begin(), result.inlier_frames.end());
    gauge_frame = *std::min_element(result.inlier_frames.begin(), result.inlier_frames.end());
    anchored = true;
    log("anchor: T_world_odom from " + std::to_string(result.inlier_frames.size()) + " of " +
        std::to_string(anchor_samples.size()) + " SCR samples, frames 0.." + std::to_string(i) +
        " replayed");
  }

  void addReadyLoops(std::size_t i, std::vector<FactorPtr>& factors) {
    for (auto it = loops.begin(); it != loops.end();) {
      if (std::max(it->i, it->j) > i) {
        ++it;
        continue;
      }
      factors.push_back(std::make_shared<LoopClosureFactor>(X(it->i), X(it->j), it->T_i_j,
                                                            it->noise, loop_kernel));
      ++summary.loop_closures;
      loops_in_flight.push_back(*it);
      it = loops.erase(it);
    }
  }

  /// One smoother update with everything pending plus `extra` factors and `values`. If the
  /// smoother throws (and so is unchanged), the priors, removals and loops stay queued.
  void flushUpdate(std::vector<FactorPtr> extra, const Values& values) {
    const std::size_t num_priors = pending_factors.size();
    std::vector<FactorPtr> factors = std::move(pending_factors);
    factors.insert(factors.end(), extra.begin(), extra.end());
    backend::UpdateResult result;
    try {
      result = smoother.update(factors, values, pending_removals);
    } catch (...) {
      factors.resize(num_priors);
      pending_factors = std::move(factors);
      // A loop closure is the one user-given measurement here: dropped, so that a factor the
      // smoother cannot take does not fail every later update.
      summary.loop_closures -= loops_in_flight.size();
      summary.loop_closures_rejected += loops_in_flight.size();
      if (!loops_in_flight.empty()) {
        log("update failed: its " + std::to_string(loops_in_flight.size()) +
            " loop closure(s) dropped");
      }
      loops_in_flight.clear();
      throw;
    }
    loops_in_flight.clear();
    newest_marginal.reset();
    for (std::size_t k = 0; k < num_priors; ++k) {
      records[pending_records[k] - records_offset].id = result.new_factor_ids[k];
    }
    pending_factors.clear();
    pending_records.clear();
    pending_removals.clear();
  }

  void handle(const StrategyDecision& decision) {
    if (decision.accepted) {
      queuePrior(decision.frame, *decision.scr);
    } else {
      ++rejections[decision.rejected_by];
    }
  }

  /// Re-checks priors old enough; queues the removal of those the estimate now rejects.
  void recheckPriors(double threshold) {
    const std::size_t now = processed - 1;
    while (!records.empty() && records.front().id &&
           now >= records.front().inserted_at +
                      static_cast<std::size_t>(params.retraction.recheck_after_frames)) {
      const PriorRecord& record = records.front();
      const Vector6 r = estimate(record.frame).between(record.T_world_body).Log();
      if (mahalanobisSquared(r, record.covariance) > threshold) {
        pending_removals.push_back(*record.id);
        has_prior[record.frame] = false;
        ++summary.scr_priors_retracted;
      }
      records.pop_front();
      ++records_offset;
    }
  }

  /// Whether a SLAM step is beyond max_step_m / max_step_rad: a SLAM failure, not motion.
  bool isBreak(const SE3& T_step) const {
    return T_step.translation().norm() > params.odometry.max_step_m ||
           T_step.rotation().angle() > params.odometry.max_step_rad;
  }

  /// The odometry noise, or for a break one as loose as the step itself (logged once).
  NoiseModel odometryNoiseOfStep(std::size_t i, const SE3& T_step) {
    const OdometryNoiseParams& o = params.odometry;
    if (!isBreak(T_step)) {
      return poseNoise(o.rotation_sigma_rad,
                       odometryTranslationSigma(o, T_step.translation().norm()));
    }
    const double distance = T_step.translation().norm();
    const double angle = T_step.rotation().angle();
    const double sigma_m = std::max(distance, o.max_step_m);
    const double sigma_rad = std::max(angle, o.max_step_rad);
    if (!summary.odometry_breaks.empty() && summary.odometry_breaks.back() >= i) {
      return poseNoise(sigma_rad, sigma_m);  // a frame built again (replay after a failure)
    }
    summary.odometry_breaks.push_back(i);
    log("odometry break at frame " + std::to_string(i) + ": a SLAM step of " +
        numberForMessage(distance) + " m / " + numberForMessage(angle) +
        " rad, above the odometry's max_step_m / max_step_rad; its factor gets sigmas " +
        numberForMessage(sigma_m) + " m / " + numberForMessage(sigma_rad) + " rad");
    return poseNoise(sigma_rad, sigma_m);
  }

  /// Variables and factors of frame i; `chained`: start X(i) from the estimate of X(i-1),
  /// otherwise from the anchor (frames replayed in one batch).
  void frameFactors(std::size_t i, bool chained, std::vector<FactorPtr>& factors, Values& values) {
    if (i == 0) {
      values.insert(X(0), summary.T_world_odom * slam[0]);
      if (params.anchor_mode == AnchorMode::kGroundTruthFirst) {
        factors.push_back(std::make_shared<PriorFactor>(
            X(0), *T_world_body_first,
            poseNoise(params.first_pose_sigma_rad, params.first_pose_sigma_m)));
      }
    } else {
      const SE3 T_slam_step = slam[i - 1].between(slam[i]);
      const SE3 T_prev_curr = odometry_bias.corrected(T_slam_step);
      values.insert(X(i), chained ? estimate(i - 1) * T_prev_curr : summary.T_world_odom * slam[i]);
      factors.push_back(std::make_shared<BetweenFactor>(X(i - 1), X(i), T_prev_curr,
                                                        odometryNoiseOfStep(i, T_slam_step)));
    }
    if (params.anchor_mode == AnchorMode::kEstimate && i == gauge_frame) {
      // Gauge besides the anchor's inlier priors: the anchor's own pose of its first inlier
      // frame (not of X(0): an odometry break may lie between), as loose as the consensus
      // tolerances, so that it does not bias the result.
      factors.push_back(std::make_shared<PriorFactor>(
          X(i), summary.T_world_odom * slam[i],
          poseNoise(params.anchor.rotation_tol_rad, params.anchor.translation_tol_m)));
    }
    if (anchor_inliers.count(i)) queuePrior(i, *scr(i));
    addReadyLoops(i, factors);
  }

  /// The strategy's step and the re-checks once frame i is in the smoother.
  void afterUpdate(std::size_t i, double retract_threshold) {
    processed = i + 1;
    odometry_bias.observe(*this, has_prior);
    if (auto decision = strategy.step(*this)) handle(*decision);
    if (params.retraction.enabled) recheckPriors(retract_threshold);
    if ((i + 1) % static_cast<std::size_t>(params.log_every_frames) == 0) {
      log("frame " + std::to_string(i + 1) + ": " + std::to_string(summary.scr_queries) +
          " SCR queries, " + std::to_string(summary.scr_priors_inserted) + " priors");
    }
  }

  void processFrame(std::size_t i, double retract_threshold) {
    std::vector<FactorPtr> factors;
    Values values;
    frameFactors(i, true, factors, values);
    flushUpdate(std::move(factors), values);
    afterUpdate(i, retract_threshold);
  }

  /// Every frame received but not yet in the smoother: the buffered ones once anchored, and
  /// those of an update that threw.
  void catchUp(double retract_threshold) {
    if (replay_due) replayBuffered(retract_threshold);
    while (processed < slam.size()) processFrame(processed, retract_threshold);
  }

  /// The frames buffered until the anchor was found, in one update (so that every anchor
  /// inlier prior is in before the first decision), then the strategy over them in order.
  void replayBuffered(double retract_threshold) {
    const std::size_t first = processed;
    std::vector<FactorPtr> factors;
    Values values;
    for (std::size_t i = first; i < slam.size(); ++i) frameFactors(i, false, factors, values);
    flushUpdate(std::move(factors), values);
    replay_due = false;
    for (std::size_t i = first; i < slam.size(); ++i) afterUpdate(i, retract_threshold);
  }
};

namespace {

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

FusionPipeline::FusionPipeline(const FusionParams& params, Strategy strategy, ScrSource scr_source,
                               std::optional<SE3> T_world_body_first)
    : impl_(std::make_unique<Impl>(params, std::move(strategy), std::move(scr_source),
                                   T_world_body_first)) {}

FusionPipeline::~FusionPipeline() = default;
FusionPipeline::FusionPipeline(FusionPipeline&&) noexcept = default;
FusionPipeline& FusionPipeline::operator=(FusionPipeline&&) noexcept = default;

void FusionPipeline::setLogger(Logger logger) { impl_->logger = std::move(logger); }

void FusionPipeline::addLoopClosure(std::size_t i, std::size_t j, const SE3& T_i_j,
                                    const Matrix6& information) {
  const std::string name =
      "FusionPipeline::addLoopClosure(" + std::to_string(i) + ", " + std::to_string(j) + "): ";
  if (i == j) throw InvalidArgument(name + "a loop closure between a frame and itself");
  if (!isFinite(Value(T_i_j))) throw InvalidArgument(name + "the pose is not finite");
  try {
    impl_->loops.push_back({i, j, T_i_j, NoiseModel::FromInformation(information)});
  } catch (const Error& e) {  // not finite, symmetric and positive definite
    throw InvalidArgument(name + e.what());
  }
}

void FusionPipeline::addFrame(const SE3& T_odom_body) {
  const Clock::time_point start = Clock::now();
  Impl& s = *impl_;
  if (!isFinite(Value(T_odom_body))) {
    throw InvalidArgument("FusionPipeline::addFrame: the pose of frame " +
                          std::to_string(s.slam.size()) + " is not finite");
  }
  s.slam.push_back(T_odom_body);
  s.scr_slots.emplace_back();
  s.has_prior.push_back(false);
  const double threshold = chiSquare6Quantile(s.params.retraction.quantile);
  if (!s.anchored) {
    s.tryAnchor();
    if (!s.anchored) {
      s.summary.frame_ms.push_back(msSince(start));
      return;
    }
    s.replay_due = true;
  }
  s.catchUp(threshold);
  s.summary.frame_ms.push_back(msSince(start));
}

FusionResult FusionPipeline::finish() {
  const Clock::time_point start = Clock::now();
  Impl& s = *impl_;
  if (!s.anchored) {
    const AnchorParams& a = s.params.anchor;
    const std::string why =
        s.anchor_samples_taken < static_cast<std::size_t>(a.num_samples)
            ? std::to_string(s.anchor_samples_taken) + " SCR samples (one every " +
                  std::to_string(a.sample_spacing_frames) + " frames), and the estimate needs " +
                  std::to_string(a.num_samples)
            : "no " + std::to_string(a.num_samples) + " consecutive of its " +
                  std::to_string(s.anchor_samples_taken) + " SCR samples had " +
                  std::to_string(a.min_inliers) + " that agree within " +
                  numberForMessage(a.translation_tol_m) + " m and " +
                  numberForMessage(a.rotation_tol_rad) + " rad";
    throw Error("FusionPipeline: no anchor for the world frame over " +
                std::to_string(s.slam.size()) + " frames: " + why +
                "; try --anchor gt-first, or the anchor's sample settings in the config");
  }
  s.catchUp(chiSquare6Quantile(s.params.retraction.quantile));  // after a failed update
  for (const StrategyDecision& decision : s.strategy.finish(s)) s.handle(decision);
  std::vector<FactorPtr> late_loops;  // given after both of their frames
  if (s.processed > 0) s.addReadyLoops(s.processed - 1, late_loops);
  if (!s.loops.empty()) {
    s.log("finish: " + std::to_string(s.loops.size()) +
          " loop closure(s) name a frame that never arrived; not applied");
  }
  s.summary.loop_closures_unused = s.loops.size();
  if (!s.pending_factors.empty() || !s.pending_removals.empty() || !late_loops.empty()) {
    s.flushUpdate(std::move(late_loops), Values());
  }
  FusionResult result;
  const Values estimate = s.smoother.estimate();
  result.T_world_body.reserve(s.processed);
  for (std::size_t i = 0; i < s.processed; ++i) {
    result.T_world_body.push_back(estimate.at<SE3>(X(i)));
  }
  result.summary = s.summary;
  result.summary.odometry_bias = s.odometry_bias.bias();
  result.summary.odometry_bias_windows = s.odometry_bias.windowsUsed();
  result.summary.frames = s.processed;
  for (std::size_t i = 0; i < s.processed; ++i) {
    if (s.has_prior[i]) result.summary.prior_frames.push_back(i);
  }
  for (const auto& [name, count] : s.rejections)
    result.summary.rejections.emplace_back(name, count);
  if (!result.summary.frame_ms.empty()) result.summary.frame_ms.back() += msSince(start);
  double total_ms = 0.0;
  for (double ms : result.summary.frame_ms) total_ms += ms;
  result.summary.total_s = total_ms / 1000.0;
  return result;
}

}  // namespace lcl::frontends
