#include "lcl/frontends/fusion_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>

#include "fusion_hypothesis.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

using detail::Hypothesis;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Entries after `frame` of a sorted list of decided frames.
std::size_t countAfter(const std::vector<std::size_t>& frames, std::size_t frame) {
  return static_cast<std::size_t>(frames.end() -
                                  std::upper_bound(frames.begin(), frames.end(), frame));
}

}  // namespace

struct FusionPipeline::Impl {
  FusionParams params;
  StrategyFactory make_strategy;  // empty: no recovery
  Logger logger;
  detail::ScrCache scr_cache;
  std::vector<detail::PendingLoop> loops;  // every one given, for challengers and take-overs
  std::unique_ptr<Hypothesis> current;
  std::unique_ptr<Hypothesis> challenger;
  std::size_t challenge_frame = 0;  // the newest frame when the challenger was started
  std::size_t challenge_first = 0;  // the first frame the challenger decided
  std::size_t no_challenge_before = 0;
  bool challenger_checked = false;  // its world frame compared with the current estimate
  std::size_t challenges = 0;
  std::vector<std::size_t> recoveries;
  std::vector<double> frame_ms;

  Impl(const FusionParams& p, StrategyFactory factory, std::optional<Strategy> strategy,
       ScrSource source, std::optional<SE3> first)
      : params(p),
        make_strategy(std::move(factory)),
        scr_cache(std::move(source), &logger, p.max_query_fraction) {
    if (!strategy) {
      if (!make_strategy) throw InvalidArgument("FusionPipeline: make_strategy is empty");
      strategy.emplace(make_strategy());
    }
    current = std::make_unique<Hypothesis>(params, std::move(*strategy), scr_cache, first, &logger);
  }

  bool recoveryApplies() const {
    return make_strategy && params.recovery.enabled && params.anchor_mode == AnchorMode::kEstimate;
  }

  void log(const std::string& message) const {
    if (logger) logger(message);
  }

  /// Starts a challenger when the current hypothesis has rejected the recent SCR poses.
  void maybeChallenge() {
    Hypothesis& h = *current;
    if (challenger || !h.anchored || h.processed < h.slam.size()) return;
    const std::size_t now = h.newest();
    const auto window = static_cast<std::size_t>(params.recovery.window_frames);
    if (now < no_challenge_before || now < h.last_accepted_frame + window) return;
    const std::size_t rejected = countAfter(h.rejected_frames, now - window);
    if (2 * rejected < window) return;
    // From the first frame of the rejected run (after the previous challenge's start).
    const std::size_t first =
        std::max(h.last_accepted_frame + 1, challenges == 0 ? 0 : challenge_first + window);
    challenge_first = first;
    ++challenges;
    challenge_frame = now;
    no_challenge_before = now + window;
    log("frame " + std::to_string(now) + ": no SCR pose accepted since frame " +
        std::to_string(h.last_accepted_frame) + " and " + std::to_string(rejected) +
        " rejected; a challenger estimates the world frame from frame " + std::to_string(first) +
        " on");
    challenger = std::make_unique<Hypothesis>(
        params, make_strategy(), scr_cache, std::nullopt, &logger,
        std::vector<SE3>(h.slam.begin(), h.slam.begin() + static_cast<std::ptrdiff_t>(first)),
        "challenger: ");
    challenger_checked = false;
    for (const detail::PendingLoop& loop : loops) addLoopTo(*challenger, loop);
    feedChallenger();
  }

  /// A challenger has no variables before it joined: loops reaching back further are left out.
  static void addLoopTo(Hypothesis& h, const detail::PendingLoop& loop) {
    if (std::min(loop.i, loop.j) >= h.start_frame) h.addLoop(loop);
  }

  /// Gives the challenger the frames it has not had (the current hypothesis has them all). An
  /// exception of the user's SCR source passes through (the challenger catches up with the next
  /// frame); anything else drops the challenger, and the current hypothesis goes on.
  void feedChallenger() {
    scr_cache.takeSourceFailure();
    try {
      const std::vector<SE3>& slam = current->slam;
      while (challenger->slam.size() < slam.size()) {
        challenger->addFrame(slam[challenger->slam.size()]);
      }
    } catch (const std::exception& e) {
      if (scr_cache.takeSourceFailure()) throw;
      log(std::string("challenger dropped: ") + e.what());
      challenger.reset();
    }
  }

  void dropChallenger(const std::string& why) {
    log("frame " + std::to_string(current->newest()) + ": challenger dropped: " + why);
    challenger.reset();
  }

  /// The challenger replaces the current hypothesis and takes over its earlier priors (it
  /// stays in place if that throws). Returns whether it did.
  bool takeOver() {
    std::vector<detail::PendingLoop> left_out;
    for (const detail::PendingLoop& loop : loops) {
      if (std::min(loop.i, loop.j) < challenger->start_frame) left_out.push_back(loop);
    }
    const std::size_t joined = challenger->start_frame;
    try {
      const std::size_t adopted =
          challenger->adoptEarlierPriors(*current, params.recovery.adopt_quantile, left_out);
      log("the " + std::to_string(joined) + " frames before the challenger joined added back, " +
          "with " + std::to_string(adopted) + " of the replaced hypothesis's SCR priors on them");
    } catch (const std::exception& e) {
      dropChallenger(std::string("taking over the earlier frames failed: ") + e.what());
      return false;
    }
    current = std::move(challenger);
    current->log_prefix.clear();
    return true;
  }

  /// The challenge's outcome, if due (RecoveryParams).
  void judgeChallenge() {
    if (!challenger) return;
    const RecoveryParams& r = params.recovery;
    const std::size_t now = current->newest();
    if (!challenger->anchored) {
      if (now >= challenge_frame + static_cast<std::size_t>(r.window_frames)) {
        dropChallenger("no consensus among its SCR samples");
      }
      return;
    }
    if (challenger->processed < current->slam.size()) return;  // behind after a failure
    if (!challenger_checked) {                                 // once, when it has a world frame
      challenger_checked = true;
      const std::size_t g = challenger->gauge_frame;
      const SE3 T_current = current->estimate(g);
      const SE3 T_challenger = challenger->estimate(g);
      if ((T_current.translation() - T_challenger.translation()).norm() <=
              params.anchor.translation_tol_m &&
          T_current.rotation().between(T_challenger.rotation()).angle() <=
              params.anchor.rotation_tol_rad) {
        dropChallenger("its world frame agrees with the current estimate");
        return;
      }
    }
    const std::size_t a = countAfter(current->accepted_frames, challenge_frame);
    const std::size_t b = countAfter(challenger->accepted_frames, challenge_frame);
    if (a >= b + static_cast<std::size_t>(r.win_margin)) {
      dropChallenger("the current hypothesis accepted " + std::to_string(a) +
                     " SCR poses since the challenge, the challenger " + std::to_string(b));
      return;
    }
    if (now < challenge_frame + static_cast<std::size_t>(r.decision_frames)) return;
    if (static_cast<double>(b) > r.win_ratio * static_cast<double>(a) + r.win_margin) {
      log("frame " + std::to_string(now) + ": the challenger accepted " + std::to_string(b) +
          " SCR poses since frame " + std::to_string(challenge_frame) +
          ", the current hypothesis " + std::to_string(a) +
          ": the challenger's world frame replaces it");
      if (takeOver()) recoveries.push_back(now);
    } else {
      dropChallenger("it accepted " + std::to_string(b) + " SCR poses in " +
                     std::to_string(r.decision_frames) + " frames, the current hypothesis " +
                     std::to_string(a));
    }
  }
};

FusionPipeline::FusionPipeline(const FusionParams& params, StrategyFactory make_strategy,
                               ScrSource scr_source, std::optional<SE3> T_world_body_first)
    : impl_(std::make_unique<Impl>(params, std::move(make_strategy), std::nullopt,
                                   std::move(scr_source), T_world_body_first)) {}

FusionPipeline::FusionPipeline(const FusionParams& params, Strategy strategy, ScrSource scr_source,
                               std::optional<SE3> T_world_body_first)
    : impl_(std::make_unique<Impl>(params, StrategyFactory(), std::move(strategy),
                                   std::move(scr_source), T_world_body_first)) {}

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
  std::optional<NoiseModel> noise;
  try {
    noise = NoiseModel::FromInformation(information);
  } catch (const Error& e) {  // not finite, symmetric and positive definite
    throw InvalidArgument(name + e.what());
  }
  const detail::PendingLoop loop{i, j, T_i_j, *noise};
  Impl& s = *impl_;
  if (s.recoveryApplies()) s.loops.push_back(loop);
  s.current->addLoop(loop);
  if (s.challenger) s.addLoopTo(*s.challenger, loop);
}

void FusionPipeline::addFrame(const SE3& T_odom_body) {
  const Clock::time_point start = Clock::now();
  Impl& s = *impl_;
  if (!isFinite(Value(T_odom_body))) {
    throw InvalidArgument("FusionPipeline::addFrame: the pose of frame " +
                          std::to_string(s.current->slam.size()) + " is not finite");
  }
  s.scr_cache.addFrame();
  struct RecordTime {  // also when the update throws
    std::vector<double>& frame_ms;
    Clock::time_point start;
    ~RecordTime() { frame_ms.push_back(msSince(start)); }
  } record{s.frame_ms, start};
  // The current hypothesis first: an exception from the user's source reaches the caller.
  s.current->addFrame(T_odom_body);
  if (!s.recoveryApplies()) return;
  if (s.challenger) s.feedChallenger();
  s.judgeChallenge();
  if (!s.challenger) s.maybeChallenge();
}

FusionResult FusionPipeline::finish() {
  const Clock::time_point start = Clock::now();
  Impl& s = *impl_;
  if (s.challenger) {
    s.dropChallenger("the stream ended before the challenge was decided");
  }
  FusionResult result = s.current->finish();
  result.summary.challenges = s.challenges;
  result.summary.recoveries = s.recoveries;
  result.summary.frame_ms = s.frame_ms;
  if (!result.summary.frame_ms.empty()) result.summary.frame_ms.back() += msSince(start);
  double total_ms = 0.0;
  for (double ms : result.summary.frame_ms) total_ms += ms;
  result.summary.total_s = total_ms / 1000.0;
  return result;
}

}  // namespace lcl::frontends
