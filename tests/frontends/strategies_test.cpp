// Selectors, filters and their composition on synthetic streams with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "lcl/frontends/strategies/strategy.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "synthetic_stream.hpp"

namespace lcl::frontends {
namespace {

using testing::SyntheticStream;

Vector6 tangent(double wx, double wy, double wz, double vx, double vy, double vz) {
  Vector6 xi;
  xi << wx, wy, wz, vx, vy, vz;
  return xi;
}

/// Straight for `n` frames at 1 m per frame, with a 90-degree left turn over frames
/// [turn_start, turn_start + 20).
std::vector<double> oneTurn(std::size_t n, std::size_t turn_start) {
  std::vector<double> yaw_rate(n, 0.0);
  for (std::size_t j = turn_start; j < turn_start + 20 && j < n; ++j) yaw_rate[j] = M_PI / 40;
  return yaw_rate;
}

/// The decisions of `strategy` as frames 0 .. frames - 1 arrive one by one.
std::vector<StrategyDecision> stepThrough(Strategy& strategy, SyntheticStream& stream,
                                          std::size_t frames) {
  std::vector<StrategyDecision> decisions;
  for (std::size_t n = 0; n < frames; ++n) {
    stream.setNewest(n);
    if (auto d = strategy.step(stream)) decisions.push_back(*d);
  }
  return decisions;
}

TEST(DenseSelector, SelectsEveryFrame) {
  SyntheticStream stream(SyntheticStream::drive(5, 1.0, {}));
  DenseSelector selector;
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(selector.select(stream, i));
}

TEST(IntervalSelector, SelectsMultiplesOfN) {
  SyntheticStream stream(SyntheticStream::drive(25, 1.0, {}));
  IntervalSelector selector(10);
  std::vector<std::size_t> selected;
  for (std::size_t i = 0; i < 25; ++i) {
    if (selector.select(stream, i)) selected.push_back(i);
  }
  EXPECT_EQ(selected, (std::vector<std::size_t>{0, 10, 20}));
  EXPECT_THROW(IntervalSelector(0), InvalidArgument);
}

TEST(TurningSelector, FindsTheFirstFrameWhoseWindowExceedsTheThreshold) {
  // Window 30 (h = 14), 20 turning frames of pi/40 rad each: the window sum exceeds 1.0 rad
  // once it holds 13 of them, first at i = 98 (window 84..112 holds frames 100..112).
  SyntheticStream stream(SyntheticStream::drive(400, 1.0, oneTurn(400, 100)));
  TurningSelector selector(TurningSelectorParams{30, 1.0, 100});
  EXPECT_EQ(selector.delay(), 14u);
  EXPECT_NEAR(selector.windowRotation(stream, 97), 12 * M_PI / 40, 1e-9);
  EXPECT_NEAR(selector.windowRotation(stream, 98), 13 * M_PI / 40, 1e-9);
  std::vector<std::size_t> keys;
  for (std::size_t i = 0; i < 400; ++i) {
    if (selector.select(stream, i)) keys.push_back(i);
  }
  EXPECT_EQ(keys, (std::vector<std::size_t>{98}));
}

TEST(TurningSelector, SkipsFramesAfterAKeyFrame) {
  // Two turns 60 frames apart; each window sum stays above 1.0 rad for frames 98..121 and
  // 158..181. Skip 100: only frame 98 (158 is within the skip). Skip 10: a key frame every
  // 11 frames while the sum stays above the threshold.
  std::vector<double> yaw_rate = oneTurn(400, 100);
  for (std::size_t j = 160; j < 180; ++j) yaw_rate[j] = M_PI / 40;
  SyntheticStream stream(SyntheticStream::drive(400, 1.0, yaw_rate));
  auto keys = [&](int skip) {
    TurningSelector selector(TurningSelectorParams{30, 1.0, skip});
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < 400; ++i) {
      if (selector.select(stream, i)) out.push_back(i);
    }
    return out;
  };
  EXPECT_EQ(keys(100), (std::vector<std::size_t>{98}));
  EXPECT_EQ(keys(10), (std::vector<std::size_t>{98, 109, 120, 158, 169, 180}));
}

// `--strategy turning` (its default configuration, without a query budget here): one SCR pose
// per key frame, the paper's count, where the window-mean refinement of `interval` looks at
// three.
TEST(TurningSelector, TheTurningStrategyQueriesOnlyItsKeyFrames) {
  std::vector<double> yaw_rate = oneTurn(600, 100);
  for (std::size_t j = 400; j < 420; ++j) yaw_rate[j] = -M_PI / 40;
  const auto queries = [&](const FusionConfig& config) {
    SyntheticStream stream(SyntheticStream::drive(600, 1.0, yaw_rate));
    Strategy strategy = makeStrategy(config);
    std::vector<std::size_t> accepted;
    for (const StrategyDecision& d : stepThrough(strategy, stream, 600)) {
      if (d.accepted) accepted.push_back(d.frame);
    }
    EXPECT_EQ(accepted, (std::vector<std::size_t>{98, 398}));
    return stream.queries();
  };
  FusionConfig turning = FusionConfig::defaultsFor(StrategyKind::kTurning);
  EXPECT_EQ(queries(turning), 2u);
  turning.turning_refine_window_len = 3;
  EXPECT_EQ(queries(turning), 6u);
}

TEST(TurningSelector, RejectsInvalidParameters) {
  EXPECT_THROW(TurningSelector(TurningSelectorParams{0, 1.0, 100}), InvalidArgument);
  EXPECT_THROW(TurningSelector(TurningSelectorParams{30, -1.0, 100}), InvalidArgument);
  EXPECT_THROW(TurningSelector(TurningSelectorParams{30, 1.0, -1}), InvalidArgument);
}

TEST(UncertaintySelector, QueriesOnlyAboveTheBudgetAndAfterTheGap) {
  SyntheticStream stream(SyntheticStream::drive(100, 1.0, {}));
  UncertaintySelector selector(UncertaintySelectorParams{0.5, 20});
  stream.setMarginal(Matrix6::Identity() * 0.01);  // position sigma sqrt(0.03) = 0.17 m
  EXPECT_FALSE(selector.select(stream, 0));
  stream.setMarginal(Matrix6::Identity() * 1.0);  // sqrt(3) m
  EXPECT_TRUE(selector.select(stream, 1));
  EXPECT_FALSE(selector.select(stream, 20));  // within 20 frames of frame 1
  EXPECT_TRUE(selector.select(stream, 21));
  EXPECT_NEAR(positionSigma(Matrix6::Identity() * 1.0), std::sqrt(3.0), 1e-12);
}

TEST(MotionConsistencyFilter, AcceptsConsistentPosesAndRejectsAnOutlier) {
  SyntheticStream stream(SyntheticStream::drive(40, 1.0, {}));
  MotionConsistencyFilter filter(WindowFilterParams{11, 1.0, 0.1});
  EXPECT_EQ(filter.delay(), 5u);
  EXPECT_TRUE(filter.check(stream, 20, *stream.scr(20)).accepted);

  stream.setScrError(20, tangent(0, 0, 0, 0, 2.0, 0));  // 2 m sideways
  const FilterVerdict lateral = filter.check(stream, 20, *stream.scr(20));
  EXPECT_FALSE(lateral.accepted);
  EXPECT_GT(lateral.translation_stat, 1.0);

  stream.setScrError(25, tangent(0, 0, 0.2, 0, 0, 0));  // 0.2 rad of yaw
  const FilterVerdict rotated = filter.check(stream, 25, *stream.scr(25));
  EXPECT_FALSE(rotated.accepted);
  EXPECT_NEAR(rotated.rotation_stat, 10 * 0.2, 1e-9);
}

TEST(MotionConsistencyFilter, IsBypassedWhenTheEstimateIsUncertain) {
  SyntheticStream stream(SyntheticStream::drive(40, 1.0, {}));
  stream.setScrError(20, tangent(0, 0, 0, 0, 2.0, 0));  // 2 m sideways: fails the test
  WindowFilterParams params{11, 1.0, 0.1};
  params.bypass_sigma_m = 0.8;
  MotionConsistencyFilter filter(params);
  stream.setMarginal(Matrix6::Identity() * 0.01);  // RMS position error 0.17 m: tested
  EXPECT_FALSE(filter.check(stream, 20, *stream.scr(20)).accepted);
  stream.setMarginal(Matrix6::Identity() * 0.25);  // 0.87 m: bypassed, left to the gate
  EXPECT_TRUE(filter.check(stream, 20, *stream.scr(20)).accepted);
  params.bypass_sigma_m = -1.0;
  EXPECT_THROW(MotionConsistencyFilter{params}, InvalidArgument);
}

TEST(MotionConsistencyFilter, CannotSeeAnOffsetSharedByTheWholeWindow) {
  // One wrong place seen for many frames: every SCR pose 3 m off the same way. The relative
  // motions agree, so the consistency test passes; the gate (below) must catch it.
  SyntheticStream stream(SyntheticStream::drive(40, 1.0, {}));
  for (std::size_t i = 0; i < 40; ++i) stream.setScrError(i, tangent(0, 0, 0, 0, 3.0, 0));
  MotionConsistencyFilter filter(WindowFilterParams{11, 1.0, 0.1});
  EXPECT_TRUE(filter.check(stream, 20, *stream.scr(20)).accepted);
  MahalanobisGate gate(MahalanobisGateParams{0.999});
  EXPECT_FALSE(gate.check(stream, 20, *stream.scr(20)).accepted);
}

TEST(WindowMeanFilter, ComparesTheWindowAverages) {
  SyntheticStream stream(SyntheticStream::drive(40, 1.0, {}));
  WindowMeanFilter filter(WindowFilterParams{5, 1.0, 0.1});
  EXPECT_EQ(filter.delay(), 2u);
  // Errors of +-1.5 m that average to 0.3 m over the window pass ...
  const double offsets[] = {1.5, -1.5, 1.5, -1.5, 1.5};
  for (std::size_t k = 0; k < 5; ++k)
    stream.setScrError(18 + k, tangent(0, 0, 0, offsets[k], 0, 0));
  const FilterVerdict mixed = filter.check(stream, 20, *stream.scr(20));
  EXPECT_TRUE(mixed.accepted);
  EXPECT_NEAR(mixed.translation_stat, 0.3, 1e-9);
  // ... a shared offset of 1.2 m does not.
  for (std::size_t k = 0; k < 5; ++k) stream.setScrError(18 + k, tangent(0, 0, 0, 0, 1.2, 0));
  const FilterVerdict shifted = filter.check(stream, 20, *stream.scr(20));
  EXPECT_FALSE(shifted.accepted);
  EXPECT_NEAR(shifted.translation_stat, 1.2, 1e-9);
  EXPECT_EQ(stream.queries(), 5u);
}

TEST(MahalanobisGate, UsesTheSixDofChiSquareQuantile) {
  EXPECT_NEAR(chiSquare6Quantile(0.999), 22.4577, 1e-3);
  EXPECT_NEAR(chiSquare6Quantile(0.5), 5.3481, 1e-3);
  SyntheticStream stream(SyntheticStream::drive(10, 1.0, {}));
  stream.setMarginal(Matrix6::Identity() * 0.01);
  stream.setScrCovariance(Matrix6::Identity() * 0.01);
  MahalanobisGate gate(MahalanobisGateParams{0.999});
  stream.setScrError(5, tangent(0, 0, 0, 0.2, 0, 0));  // d² = 0.04 / 0.02 = 2
  const FilterVerdict close = gate.check(stream, 5, *stream.scr(5));
  EXPECT_TRUE(close.accepted);
  EXPECT_NEAR(close.translation_stat, 2.0, 1e-9);
  stream.setScrError(5, tangent(0, 0, 0, 0.7, 0, 0));  // d² = 24.5
  EXPECT_FALSE(gate.check(stream, 5, *stream.scr(5)).accepted);
  EXPECT_THROW(MahalanobisGate(MahalanobisGateParams{1.0}), InvalidArgument);
}

TEST(Strategy, DecidesLateByTheLargestDelayAndFlushesAtTheEnd) {
  SyntheticStream stream(SyntheticStream::drive(30, 1.0, {}));
  std::vector<std::unique_ptr<Filter>> filters;
  filters.push_back(std::make_unique<MotionConsistencyFilter>(WindowFilterParams{11, 1.0, 0.1}));
  filters.push_back(std::make_unique<MahalanobisGate>(MahalanobisGateParams{}));
  Strategy strategy(std::make_unique<IntervalSelector>(10), std::move(filters));
  EXPECT_EQ(strategy.delay(), 5u);
  EXPECT_EQ(strategy.name(), "interval+motion_consistency+mahalanobis_gate");
  stream.setScrError(20, tangent(0, 0, 0, 0, 2.0, 0));
  std::vector<StrategyDecision> decisions;
  for (std::size_t n = 0; n < 25; ++n) {
    stream.setNewest(n);
    if (auto d = strategy.step(stream)) {
      EXPECT_EQ(d->frame + 5, n);  // decided half a window late
      decisions.push_back(*d);
    }
  }
  stream.setNewest(29);
  for (const StrategyDecision& d : strategy.finish(stream)) decisions.push_back(d);
  ASSERT_EQ(decisions.size(), 3u);
  EXPECT_TRUE(decisions[0].accepted);
  EXPECT_TRUE(decisions[1].accepted);
  EXPECT_FALSE(decisions[2].accepted);
  EXPECT_EQ(decisions[2].frame, 20u);
  EXPECT_EQ(decisions[2].rejected_by, "motion_consistency");
}

TEST(Strategy, ReportsAFrameWithoutAnScrPose) {
  SyntheticStream stream(SyntheticStream::drive(5, 1.0, {}));
  stream.dropScr(0);
  Strategy strategy(std::make_unique<DenseSelector>(), {});
  stream.setNewest(0);
  const auto decision = strategy.step(stream);
  ASSERT_TRUE(decision);
  EXPECT_FALSE(decision->accepted);
  EXPECT_EQ(decision->rejected_by, "no_scr_pose");
}

// A selection the query budget cannot pay for is rejected without asking the localizer, and
// is not passed on to the next frames (they were not selected).
TEST(Strategy, RejectsASelectionBeyondTheQueryBudgetWithoutQuerying) {
  SyntheticStream stream(SyntheticStream::drive(50, 1.0, {}));
  stream.dropScr(10);  // frame 10's selection passes to 11
  stream.setQueryBudget(3);
  Strategy strategy(std::make_unique<IntervalSelector>(10), {}, ScrRetryParams{5, 0});
  const std::vector<StrategyDecision> decisions = stepThrough(strategy, stream, 50);
  ASSERT_EQ(decisions.size(), 6u);
  EXPECT_TRUE(decisions[0].accepted);
  EXPECT_EQ(decisions[1].rejected_by, "no_scr_pose");  // frame 10: a query without a pose
  EXPECT_EQ(decisions[2].frame, 11u);
  EXPECT_TRUE(decisions[2].accepted);
  for (std::size_t k = 3; k < 6; ++k) {  // frames 20, 30, 40
    EXPECT_EQ(decisions[k].frame, 10 * (k - 1));
    EXPECT_FALSE(decisions[k].accepted);
    EXPECT_FALSE(decisions[k].scr);
    EXPECT_EQ(decisions[k].rejected_by, "query_budget");
  }
  EXPECT_EQ(stream.queries(), 3u);
}

/// Every decision of an interval-10 strategy under a budget of `fraction` of the frames: the
/// frame decided, the newest frame then, and the outcome ("ok" or what rejected it).
struct Decided {
  std::size_t frame;
  std::size_t at;
  std::string outcome;
  bool operator==(const Decided& o) const {
    return frame == o.frame && at == o.at && outcome == o.outcome;
  }
};
std::ostream& operator<<(std::ostream& out, const Decided& d) {
  return out << "{" << d.frame << " at " << d.at << ": " << d.outcome << "}";
}
std::vector<Decided> decideUnderBudget(double fraction, std::size_t frames, ScrRetryParams retry,
                                       const std::vector<std::size_t>& without_scr = {}) {
  SyntheticStream stream(SyntheticStream::drive(frames, 1.0, {}));
  for (std::size_t i : without_scr) stream.dropScr(i);
  stream.setQueryFraction(fraction);
  Strategy strategy(std::make_unique<IntervalSelector>(10), {}, retry);
  std::vector<Decided> decided;
  const auto record = [&](const StrategyDecision& d, std::size_t at) {
    decided.push_back({d.frame, at, d.accepted ? "ok" : d.rejected_by});
  };
  for (std::size_t n = 0; n < frames; ++n) {
    stream.setNewest(n);
    if (auto d = strategy.step(stream)) record(*d, n);
    EXPECT_LE(static_cast<double>(stream.queries()), fraction * static_cast<double>(n + 1) + 1e-9);
  }
  for (const StrategyDecision& d : strategy.finish(stream)) record(d, frames - 1);
  return decided;
}

// With a budget of 1 query per 20 frames, selections on every 10th frame that wait up to 30
// frames for it: frame 0 is decided at frame 19, frame 10 at 39, frame 20 expires at 51 (its
// query would be affordable only at 59), frame 30 goes in at 59, and at the end 40 and 50
// are rejected. Without waiting, frames 20 and 40 alone are affordable when selected.
TEST(Strategy, ADeferredSelectionWaitsForTheQueryBudget) {
  EXPECT_EQ(decideUnderBudget(0.05, 60, ScrRetryParams{0, 30}),
            (std::vector<Decided>{{0, 19, "ok"},
                                  {10, 39, "ok"},
                                  {20, 51, "query_budget"},
                                  {30, 59, "ok"},
                                  {40, 59, "query_budget"},
                                  {50, 59, "query_budget"}}));
  EXPECT_EQ(decideUnderBudget(0.05, 60, ScrRetryParams{0, 0}),
            (std::vector<Decided>{{0, 0, "query_budget"},
                                  {10, 10, "query_budget"},
                                  {20, 20, "ok"},
                                  {30, 30, "query_budget"},
                                  {40, 40, "ok"},
                                  {50, 50, "query_budget"}}));
}

// Waiting selections keep their order: at frame 10 (a budget of 1 per 11 frames) the query
// goes to frame 0, waiting since then, and the new selection of frame 10 queues behind it
// (frame 30, still waiting at the end, is rejected).
TEST(Strategy, ANewSelectionQueuesBehindTheWaitingOnes) {
  EXPECT_EQ(decideUnderBudget(1.0 / 11.0, 40, ScrRetryParams{0, 30}),
            (std::vector<Decided>{
                {0, 10, "ok"}, {10, 21, "ok"}, {20, 32, "ok"}, {30, 39, "query_budget"}}));
}

// A waiting selection whose frame has no SCR pose passes on to the next frame, first in line,
// as a selection decided at once does (retry_frames).
TEST(Strategy, AWaitingSelectionWithoutAnScrPosePassesToTheNextFrame) {
  EXPECT_EQ(decideUnderBudget(0.1, 80, ScrRetryParams{2, 30}, {0}),
            (std::vector<Decided>{{0, 9, "no_scr_pose"},
                                  {1, 19, "ok"},
                                  {10, 29, "ok"},
                                  {20, 39, "ok"},
                                  {30, 49, "ok"},
                                  {40, 59, "ok"},
                                  {50, 69, "ok"},
                                  {60, 79, "ok"},
                                  {70, 79, "query_budget"}}));
}

// A window filter's SCR window is charged with its candidate: frame 0 needs frames 0 and 1 (the
// window is clipped at the start), frame 10 needs 9, 10 and 11, which a budget of 4 cannot pay
// for, so the window mean never judges frame 10 without its neighbours.
TEST(Strategy, ChargesTheScrWindowOfItsFiltersWithTheCandidate) {
  SyntheticStream stream(SyntheticStream::drive(30, 1.0, {}));
  stream.setQueryBudget(4);
  std::vector<std::unique_ptr<Filter>> filters;
  filters.push_back(std::make_unique<WindowMeanFilter>(WindowFilterParams{3, 1.0, 0.1}));
  Strategy strategy(std::make_unique<IntervalSelector>(10), std::move(filters));
  const std::vector<StrategyDecision> decisions = stepThrough(strategy, stream, 30);
  ASSERT_EQ(decisions.size(), 3u);
  EXPECT_TRUE(decisions[0].accepted);
  EXPECT_EQ(decisions[1].rejected_by, "query_budget");
  EXPECT_EQ(decisions[2].rejected_by, "query_budget");
  EXPECT_EQ(stream.queries(), 2u);
}

// SCR at a third of the LiDAR rate (frames 1, 4, 7, ...): a selection on a frame without a pose
// passes to the next frames until one has a pose, within the retry budget.
TEST(Strategy, PassesASelectionWithoutAnScrPoseOnToTheNextFrames) {
  const auto decide_all = [](std::size_t retry_frames, std::size_t scr_every) {
    SyntheticStream stream(SyntheticStream::drive(60, 1.0, {}));
    for (std::size_t i = 0; i < 60; ++i) {
      if (i % scr_every != 1) stream.dropScr(i);
    }
    Strategy strategy(std::make_unique<IntervalSelector>(20), {}, ScrRetryParams{retry_frames, 0});
    std::vector<StrategyDecision> decisions = stepThrough(strategy, stream, 60);
    return std::make_pair(decisions, stream.queries());
  };
  const auto [retried, retried_queries] = decide_all(10, 3);
  std::vector<std::size_t> accepted;
  for (const StrategyDecision& d : retried) {
    if (d.accepted) accepted.push_back(d.frame);
  }
  // 0 -> 1, 20 -> 22, 40 -> 43 (frame 40 is 1 mod 3: 40 itself has a pose).
  EXPECT_EQ(accepted, (std::vector<std::size_t>{1, 22, 40}));
  EXPECT_EQ(retried.size(), 6u);  // and 0, 20, 21 without a pose
  EXPECT_EQ(retried_queries, 6u);

  const auto [dropped, dropped_queries] = decide_all(0, 3);
  ASSERT_EQ(dropped.size(), 3u);
  EXPECT_EQ(dropped[0].rejected_by, "no_scr_pose");
  EXPECT_EQ(dropped[1].rejected_by, "no_scr_pose");
  EXPECT_TRUE(dropped[2].accepted);
  EXPECT_EQ(dropped_queries, 3u);

  // SCR on frames 1 and 31 only: frame 1 is reached from 0, but the budget of 10 frames runs
  // out before 31 after the selection at 20 (frames 20..30 tried) and at 40 (40..50).
  const auto [short_budget, short_queries] = decide_all(10, 30);
  std::size_t accepted_count = 0;
  for (const StrategyDecision& d : short_budget) accepted_count += d.accepted;
  EXPECT_EQ(accepted_count, 1u);
  EXPECT_EQ(short_queries, 2u + 11u + 11u);
}

}  // namespace
}  // namespace lcl::frontends
