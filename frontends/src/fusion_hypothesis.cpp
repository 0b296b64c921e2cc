#include "fusion_hypothesis.hpp"

#include <algorithm>
#include <cmath>

#include "lcl/core/exceptions.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/loop_closure_factor.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/factors/scr_prior_factor.hpp"

namespace lcl::frontends::detail {

using symbols::X;

namespace {

NoiseModel poseNoise(double sigma_rad, double sigma_m) {
  Vector6 sigmas;
  sigmas << Vector3::Constant(sigma_rad), Vector3::Constant(sigma_m);
  return NoiseModel::Diagonal(sigmas);
}

/// Frames this close to the newest one use the newest frame's marginal: in an odometry chain
/// it bounds theirs from above (the gate stays conservative) and costs one 6x6 inverse per
/// update instead of a solve along the elimination tree per query.
constexpr std::size_t kNewestMarginalProxyFrames = 50;

}  // namespace

ScrCache::ScrCache(ScrSource source, const Logger* logger, double max_query_fraction)
    : source_(std::move(source)), logger_(logger), max_query_fraction_(max_query_fraction) {
  if (!source_) throw InvalidArgument("FusionPipeline: scr_source is empty");
}

bool ScrCache::affordable(std::size_t first, std::size_t last) const {
  if (max_query_fraction_ <= 0.0) return true;
  std::size_t needed = 0;
  for (std::size_t k = first; k <= last; ++k) needed += slots_.at(k).queried ? 0 : 1;
  // The tolerance keeps an exact budget (0.01 of 300 frames: 3 queries) from rounding away.
  return needed == 0 || static_cast<double>(queries_ + needed) <=
                            max_query_fraction_ * static_cast<double>(slots_.size()) + 1e-9;
}

const std::optional<ScrMeasurement>& ScrCache::get(std::size_t i, bool overdraw) {
  static const std::optional<ScrMeasurement> kRefused;
  Slot& slot = slots_.at(i);
  if (slot.queried) return slot.measurement;
  if (!overdraw && !affordable(i, i)) return kRefused;
  try {
    slot.measurement = source_(i);
  } catch (...) {  // the frame is asked again next time
    source_failed_ = true;
    throw;
  }
  slot.queried = true;
  ++queries_;
  if (slot.measurement) {
    const ScrMeasurement& m = *slot.measurement;
    std::string problem;
    if (!isFinite(Value(m.T_world_body))) problem = "the pose is not finite";
    if (problem.empty() && m.fit) {
      try {
        m.fit->validate();
      } catch (const InvalidArgument& e) {
        problem = e.what();
      }
    }
    if (!problem.empty()) {
      if (*logger_)
        (*logger_)("frame " + std::to_string(i) + ": SCR measurement ignored: " + problem);
      slot.measurement.reset();
    }
  }
  if (!slot.measurement) ++without_pose_;
  return slot.measurement;
}

Hypothesis::Hypothesis(const FusionParams& p, Strategy s, ScrCache& cache, std::optional<SE3> first,
                       const Logger* log_to, std::vector<SE3> frames_before, std::string prefix)
    : params(p),
      strategy(std::move(s)),
      scr_cache(cache),
      T_world_body_first(first),
      logger(log_to),
      start_frame(frames_before.size()),
      joined_at(frames_before.size()),
      log_prefix(std::move(prefix)),
      smoother((p.validate(), p.smoother)),
      covariance_model(ScrCovarianceModel::ScaledBase(p.scr.covariance)),
      scr_kernel(makeKernelOrGaussian(p.scr.kernel, p.scr.kernel_parameter)),
      loop_kernel(makeKernelOrGaussian(p.loops.kernel, p.loops.kernel_parameter)),
      odometry_bias(p.odometry_bias),
      retract_threshold(chiSquare6Quantile(p.retraction.quantile)) {
  if (params.anchor_mode == AnchorMode::kGroundTruthFirst && !T_world_body_first) {
    throw InvalidArgument("FusionPipeline: anchor mode gt-first needs the first GT pose");
  }
  strategy.startAt(start_frame);
  slam = std::move(frames_before);
  has_prior.assign(start_frame, false);
  processed = start_frame;
  in_smoother = start_frame;
  Vector6 variances;
  variances << Vector3::Constant(std::pow(p.scr.covariance.base_sigma_rotation, 2)),
      Vector3::Constant(std::pow(p.scr.covariance.base_sigma_translation, 2));
  fixed_scr_covariance = variances.asDiagonal();
}

// --- FrameAccess ---------------------------------------------------------------------------

void Hypothesis::checkIndex(std::size_t i, std::size_t limit) const {
  if (i >= limit) {
    throw InvalidArgument("frame " + std::to_string(i) + " not available (have " +
                          std::to_string(limit) + ")");
  }
}

const SE3& Hypothesis::slamPose(std::size_t i) const {
  checkIndex(i, slam.size());
  return slam[i];
}

const std::optional<ScrMeasurement>& Hypothesis::scr(std::size_t i) {
  checkIndex(i, slam.size());
  return scr_cache.get(i);
}

bool Hypothesis::scrAffordable(std::size_t first, std::size_t last) const {
  checkIndex(last, slam.size());
  return scr_cache.affordable(first, last);
}

SE3 Hypothesis::estimate(std::size_t i) const {
  checkIndex(i, processed);
  if (i < start_frame) return estimate(start_frame) * slam[start_frame].between(slam[i]);
  return smoother.estimate<SE3>(X(i));
}

Matrix6 Hypothesis::marginalCovariance(std::size_t i) const {
  checkIndex(i, processed);
  i = std::max(i, start_frame);
  // Not for frames added back after a take-over: the newest marginal does not bound theirs.
  if (i + kNewestMarginalProxyFrames < processed || i < joined_at) {
    return smoother.marginalCovariance(X(i));
  }
  if (!newest_marginal) newest_marginal = smoother.marginalCovariance(X(processed - 1));
  return *newest_marginal;
}

Matrix6 Hypothesis::scrCovariance(const ScrMeasurement& m) const {
  return m.fit ? covariance_model.covariance(m.T_world_body, *m.fit) : fixed_scr_covariance;
}

// --- steps ---------------------------------------------------------------------------------

void Hypothesis::log(const std::string& message) const {
  if (*logger) (*logger)(log_prefix + message);
}

void Hypothesis::queuePrior(std::size_t frame, const ScrMeasurement& m) {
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

void Hypothesis::tryAnchor() {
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
  const std::optional<ScrMeasurement>& m = scr_cache.get(i, true);
  if (!m) return;
  anchor_sample_due = false;
  anchor_samples.push_back({i, slam[i], m->T_world_body});
  ++anchor_samples_taken;
  if (anchor_samples.size() < static_cast<std::size_t>(params.anchor.num_samples)) return;
  const AnchorResult result = estimateAnchor(anchor_samples, params.anchor);
  if (!result.found) {
    // Logged at the 1st, 2nd, 4th, 8th, ... window: an SCR in another frame fails at every one.
    if (const std::size_t n = ++anchor_windows_failed; (n & (n - 1)) == 0) {
      log("anchor: " + result.message + "; sliding the sample window (window " + std::to_string(n) +
          " without consensus, at frame " + std::to_string(i) + ")");
    }
    anchor_samples.erase(anchor_samples.begin());
    return;
  }
  summary.T_world_odom = result.T_world_odom;
  anchor_inliers.insert(result.inlier_frames.begin(), result.inlier_frames.end());
  gauge_frame = *std::min_element(result.inlier_frames.begin(), result.inlier_frames.end());
  last_accepted_frame = i;
  anchored = true;
  log("anchor: T_world_odom from " + std::to_string(result.inlier_frames.size()) + " of " +
      std::to_string(anchor_samples.size()) + " SCR samples, frames " +
      std::to_string(start_frame) + ".." + std::to_string(i) + " replayed");
}

void Hypothesis::addReadyLoops(std::size_t i, std::vector<FactorPtr>& factors) {
  for (auto it = loops.begin(); it != loops.end();) {
    if (std::max(it->i, it->j) > i) {
      ++it;
      continue;
    }
    factors.push_back(
        std::make_shared<LoopClosureFactor>(X(it->i), X(it->j), it->T_i_j, it->noise, loop_kernel));
    ++summary.loop_closures;
    loops_in_flight.push_back(*it);
    it = loops.erase(it);
  }
}

/// One smoother update with everything pending plus `extra` factors and `values`. If the
/// smoother throws (and so is unchanged), the priors, removals and loops stay queued.
void Hypothesis::flushUpdate(std::vector<FactorPtr> extra, const Values& values) {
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

namespace {

/// A deferred selection (strategy.hpp) is decided after later frames: kept sorted.
void insertSorted(std::vector<std::size_t>& frames, std::size_t frame) {
  frames.insert(std::upper_bound(frames.begin(), frames.end(), frame), frame);
}

}  // namespace

void Hypothesis::handle(const StrategyDecision& decision) {
  if (decision.accepted) {
    queuePrior(decision.frame, *decision.scr);
    // An anchor inlier has its prior already; the current hypothesis could not earn it.
    if (!anchor_inliers.count(decision.frame)) insertSorted(accepted_frames, decision.frame);
    last_accepted_frame = std::max(last_accepted_frame, decision.frame);
  } else {
    ++rejections[decision.rejected_by];
    if (decision.scr) insertSorted(rejected_frames, decision.frame);
  }
}

/// Re-checks priors old enough; queues the removal of those the estimate now rejects.
void Hypothesis::recheckPriors() {
  const std::size_t now = processed - 1;
  while (!records.empty() && records.front().id &&
         now >= records.front().inserted_at +
                    static_cast<std::size_t>(params.retraction.recheck_after_frames)) {
    const PriorRecord& record = records.front();
    const Vector6 r = estimate(record.frame).between(record.T_world_body).Log();
    if (mahalanobisSquared(r, record.covariance) > retract_threshold) {
      pending_removals.push_back(*record.id);
      has_prior[record.frame] = false;
      ++summary.scr_priors_retracted;
    }
    records.pop_front();
    ++records_offset;
  }
}

/// Whether a SLAM step is beyond max_step_m / max_step_rad: a SLAM failure, not motion.
bool Hypothesis::isBreak(const SE3& T_step) const {
  return T_step.translation().norm() > params.odometry.max_step_m ||
         T_step.rotation().angle() > params.odometry.max_step_rad;
}

/// The odometry noise, or for a break one as loose as the step itself (logged once).
NoiseModel Hypothesis::odometryNoiseOfStep(std::size_t i, const SE3& T_step, bool record) {
  const OdometryNoiseParams& o = params.odometry;
  if (!isBreak(T_step)) {
    return poseNoise(o.rotation_sigma_rad,
                     odometryTranslationSigma(o, T_step.translation().norm()));
  }
  const double distance = T_step.translation().norm();
  const double angle = T_step.rotation().angle();
  const double sigma_m = std::max(distance, o.max_step_m);
  const double sigma_rad = std::max(angle, o.max_step_rad);
  if (!record || (!summary.odometry_breaks.empty() && summary.odometry_breaks.back() >= i)) {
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
void Hypothesis::frameFactors(std::size_t i, bool chained, std::vector<FactorPtr>& factors,
                              Values& values) {
  if (i == start_frame) {
    values.insert(X(i), summary.T_world_odom * slam[i]);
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
void Hypothesis::afterUpdate(std::size_t i) {
  processed = i + 1;
  odometry_bias.observe(*this, has_prior);
  if (auto decision = strategy.step(*this)) handle(*decision);
  if (params.retraction.enabled) recheckPriors();
  if (log_prefix.empty() && (i + 1) % static_cast<std::size_t>(params.log_every_frames) == 0) {
    log("frame " + std::to_string(i + 1) + ": " + std::to_string(scr_cache.queries()) +
        " SCR queries, " + std::to_string(summary.scr_priors_inserted) + " priors");
  }
}

void Hypothesis::processFrame(std::size_t i) {
  std::vector<FactorPtr> factors;
  Values values;
  frameFactors(i, true, factors, values);
  flushUpdate(std::move(factors), values);
  in_smoother = i + 1;
  afterUpdate(i);
}

/// Every frame received but not yet in the smoother (the buffered ones once anchored, and
/// those of an update that threw), and the steps of the frames in it whose step threw (an
/// exception of the SCR source).
void Hypothesis::catchUp() {
  if (replay_due) replayBuffered();
  while (processed < in_smoother) afterUpdate(processed);
  while (processed < slam.size()) processFrame(processed);
}

/// The frames buffered until the anchor was found, in one update (so that every anchor
/// inlier prior is in before the first decision), then the strategy over them in order.
void Hypothesis::replayBuffered() {
  const std::size_t first = processed;
  std::vector<FactorPtr> factors;
  Values values;
  for (std::size_t i = first; i < slam.size(); ++i) frameFactors(i, false, factors, values);
  flushUpdate(std::move(factors), values);
  in_smoother = slam.size();
  replay_due = false;
  while (processed < in_smoother) afterUpdate(processed);
}

void Hypothesis::addFrame(const SE3& T_odom_body) {
  slam.push_back(T_odom_body);
  has_prior.push_back(false);
  if (!anchored) {
    tryAnchor();
    if (!anchored) return;
    replay_due = true;
  }
  catchUp();
}

std::size_t Hypothesis::adoptEarlierPriors(const Hypothesis& previous, double gate_quantile,
                                           const std::vector<PendingLoop>& loops_before_start) {
  constexpr std::size_t kChunkFrames = 50;
  MahalanobisGate gate(MahalanobisGateParams{gate_quantile});
  std::size_t adopted = 0;
  const std::size_t joined = start_frame;
  while (start_frame > 0) {
    const std::size_t end = start_frame;
    const std::size_t begin = end > kChunkFrames ? end - kChunkFrames : 0;
    std::vector<FactorPtr> factors;
    Values values;
    SE3 T_world_next = estimate(end);
    for (std::size_t k = end; k-- > begin;) {
      const SE3 T_slam_step = slam[k].between(slam[k + 1]);
      const SE3 T_prev_curr = odometry_bias.corrected(T_slam_step);
      T_world_next = T_world_next * T_prev_curr.inverse();
      values.insert(X(k), T_world_next);
      factors.push_back(std::make_shared<BetweenFactor>(
          X(k), X(k + 1), T_prev_curr, odometryNoiseOfStep(k + 1, T_slam_step, false)));
    }
    flushUpdate(std::move(factors), values);
    start_frame = begin;
    for (std::size_t k = end; k-- > begin;) {
      if (!previous.has_prior[k]) continue;
      const std::optional<ScrMeasurement>& m = scr_cache.get(k);
      if (!m) continue;
      if (!gate.check(*this, k, *m).accepted) continue;
      queuePrior(k, *m);
      ++adopted;
    }
    if (!pending_factors.empty()) flushUpdate({}, Values());
  }
  for (const PendingLoop& loop : loops_before_start) addLoop(loop);
  for (std::size_t frame : previous.summary.odometry_breaks) {
    // Frame `joined` too: its step was never built forward. Sorted by finish().
    if (frame <= joined) summary.odometry_breaks.push_back(frame);
  }
  return adopted;
}

void Hypothesis::throwNoAnchor() const {
  if (slam.empty()) throw Error("FusionPipeline: finish() before any frame was added");
  const AnchorParams& a = params.anchor;
  const std::string why = anchor_samples_taken < static_cast<std::size_t>(a.num_samples)
                              ? std::to_string(anchor_samples_taken) + " SCR samples (one every " +
                                    std::to_string(a.sample_spacing_frames) +
                                    " frames), and the estimate needs " +
                                    std::to_string(a.num_samples)
                              : "no " + std::to_string(a.num_samples) + " consecutive of its " +
                                    std::to_string(anchor_samples_taken) + " SCR samples had " +
                                    std::to_string(a.min_inliers) + " that agree within " +
                                    numberForMessage(a.translation_tol_m) + " m and " +
                                    numberForMessage(a.rotation_tol_rad) +
                                    " rad (SCR poses of another body than the SLAM poses do "
                                    "that: give, or check, the extrinsic between them, lcl "
                                    "fuse --body-extrinsic)";
  throw Error("FusionPipeline: no anchor for the world frame over " + std::to_string(slam.size()) +
              " frames: " + why +
              "; try the ground-truth first pose (AnchorMode::kGroundTruthFirst, lcl fuse "
              "--anchor gt-first), or other anchor sample settings");
}

FusionResult Hypothesis::finish() {
  if (!anchored) throwNoAnchor();
  catchUp();  // after a failed update
  for (const StrategyDecision& decision : strategy.finish(*this)) handle(decision);
  std::vector<FactorPtr> late_loops;  // given after both of their frames
  if (processed > 0) addReadyLoops(processed - 1, late_loops);
  if (!loops.empty()) {
    log("finish: " + std::to_string(loops.size()) +
        " loop closure(s) name a frame that never arrived; not applied");
  }
  summary.loop_closures_unused = loops.size();
  if (!pending_factors.empty() || !pending_removals.empty() || !late_loops.empty()) {
    flushUpdate(std::move(late_loops), Values());
  }
  // Frames added back after a take-over are visited out of order (adoptEarlierPriors).
  std::sort(summary.odometry_breaks.begin(), summary.odometry_breaks.end());
  summary.odometry_breaks.erase(
      std::unique(summary.odometry_breaks.begin(), summary.odometry_breaks.end()),
      summary.odometry_breaks.end());
  FusionResult result;
  const Values values = smoother.estimate();
  result.T_world_body.reserve(processed);
  for (std::size_t i = 0; i < processed; ++i) {
    result.T_world_body.push_back(i < start_frame ? estimate(i) : values.at<SE3>(X(i)));
  }
  result.summary = summary;
  result.summary.odometry_bias = odometry_bias.bias();
  result.summary.odometry_bias_windows = odometry_bias.windowsUsed();
  result.summary.frames = processed;
  result.summary.scr_queries = scr_cache.queries();
  result.summary.scr_queries_without_pose = scr_cache.queriesWithoutPose();
  for (std::size_t i = 0; i < processed; ++i) {
    if (has_prior[i]) result.summary.prior_frames.push_back(i);
  }
  for (const auto& [name, count] : rejections) result.summary.rejections.emplace_back(name, count);
  return result;
}

}  // namespace lcl::frontends::detail
