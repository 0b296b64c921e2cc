// FusionPipeline's recovery from a wrong world frame (RecoveryParams): a challenger anchored on
// the SCR poses the current hypothesis rejects replaces it when it is right, and leaves the
// result untouched when it is a burst.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "failing_source.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "synthetic_stream.hpp"

namespace lcl::frontends {
namespace {

using testing::SyntheticStream;

/// A 1000-frame drive with turns, a SLAM drifting by a yaw bias and a scale error, SCR poses
/// with correlated 0.5 m / 0.03 rad noise, and the frames [burst_begin, burst_end) seen by the
/// SCR in a wrong place: the true poses moved by one rigid world transform (15 m, 0.3 rad), so
/// that the burst agrees with itself and with the odometry as the truth does.
struct BurstCase {
  std::size_t n;
  std::vector<SE3> gt, slam;
  std::vector<ScrMeasurement> scr;

  /// With `slam_jump_at`, the SLAM fails there: its poses from that frame on jump by 30 m and
  /// 0.5 rad (an odometry break).
  BurstCase(std::size_t burst_begin, std::size_t burst_end, std::size_t frames = 1000,
            std::optional<std::size_t> slam_jump_at = std::nullopt)
      : n(frames) {
    std::vector<double> yaw_rate(n, 0.0);
    for (std::size_t corner : {150, 420, 700, 1000}) {
      for (std::size_t j = corner; j < std::min(corner + 20, n); ++j) yaw_rate[j] = M_PI / 40;
    }
    gt = SyntheticStream::drive(n, 1.0, yaw_rate);
    Vector6 drift;
    drift << 0, 0, 0.0002, 0.003, 0, 0;
    slam = {SE3()};
    for (std::size_t i = 1; i < n; ++i) {
      slam.push_back(slam.back() * gt[i - 1].between(gt[i]) * SE3::Exp(drift));
    }
    if (slam_jump_at) {
      Vector6 jump;
      jump << 0, 0, 0.5, 30.0, 0, 0;
      for (std::size_t i = *slam_jump_at; i < n; ++i) slam[i] = SE3::Exp(jump) * slam[i];
    }
    Vector6 offset;
    offset << 0, 0, 0.3, 15.0, -4.0, 0;
    const SE3 T_wrong_world = SE3::Exp(offset);
    std::mt19937 rng(11);
    std::normal_distribution<double> unit(0.0, 1.0);
    Vector6 shared = Vector6::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      Vector6 step;
      step << 0.03 * unit(rng), 0.03 * unit(rng), 0.03 * unit(rng), 0.5 * unit(rng),
          0.5 * unit(rng), 0.5 * unit(rng);
      shared = 0.98 * shared + std::sqrt(1.0 - 0.98 * 0.98) * step;
      const SE3 T_world_body = i >= burst_begin && i < burst_end ? T_wrong_world * gt[i] : gt[i];
      scr.push_back({T_world_body * SE3::Exp(shared), ScrFit{{}, 0.7, 0.5, 3000}});
    }
  }

  ScrSource source() const {
    return [this](std::size_t i) { return std::optional<ScrMeasurement>(scr[i]); };
  }

  double ate(const std::vector<SE3>& est) const {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += (est[i].translation() - gt[i].translation()).norm();
    return sum / static_cast<double>(n);
  }
};

/// The defaults scaled to the 1000-frame case: a challenge after 60 frames without an
/// accepted pose, decided 300 frames later.
FusionConfig shortRecovery(bool enabled) {
  FusionConfig config;
  config.fusion.recovery.enabled = enabled;
  config.fusion.recovery.window_frames = 60;
  config.fusion.recovery.decision_frames = 300;
  config.fusion.recovery.win_margin = 20;
  return config;
}

/// `loop`: a loop closure with the true relative pose between these two frames.
FusionResult run(const BurstCase& c, const FusionConfig& config,
                 std::optional<std::pair<std::size_t, std::size_t>> loop = std::nullopt) {
  FusionPipeline pipeline = makeFusionPipeline(config, c.source());
  if (loop) {
    const auto [i, j] = *loop;
    pipeline.addLoopClosure(i, j, c.gt[i].between(c.gt[j]), Matrix6::Identity() * 1e4);
  }
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  return pipeline.finish();
}

TEST(Recovery, AChallengerReplacesAWorldFrameTakenFromABurstAtTheStart) {
  // All 8 anchor samples (frames 0..105) lie in the burst: the world frame is the burst's, and
  // the true poses after it are rejected as a jump away from trusted priors.
  const BurstCase c(0, 200);
  const FusionResult captured = run(c, shortRecovery(false));
  EXPECT_GT(c.ate(captured.T_world_body), 8.0);
  EXPECT_EQ(captured.summary.challenges, 0u);

  const FusionResult recovered = run(c, shortRecovery(true));
  EXPECT_GE(recovered.summary.challenges, 1u);
  ASSERT_EQ(recovered.summary.recoveries.size(), 1u);
  EXPECT_LT(recovered.summary.recoveries[0], 700u);
  EXPECT_LT(c.ate(recovered.T_world_body), 2.0) << c.ate(captured.T_world_body);
  // The frames after the burst end within the SCR noise of the truth.
  for (std::size_t i = 300; i < c.n; i += 50) {
    EXPECT_LT((recovered.T_world_body[i].translation() - c.gt[i].translation()).norm(), 2.0) << i;
  }
  EXPECT_EQ(recovered.summary.scr_queries, c.n);  // asked once per frame
  EXPECT_EQ(recovered.summary.frame_ms.size(), c.n);
}

TEST(Recovery, ATakeOverKeepsThePriorsFromBeforeTheCapture) {
  // A SLAM failure at frame 400 with a burst right after it: nothing holds the estimate
  // across the break, so it follows the burst, and the true poses after the burst are then
  // rejected. The challenger that replaces it joins after the burst; the priors of frames
  // 0..399 come back with it.
  const BurstCase c(400, 650, 1300, 400);
  const std::pair<std::size_t, std::size_t> loop{100, 1200};
  const FusionResult captured = run(c, shortRecovery(false), loop);
  const FusionResult recovered = run(c, shortRecovery(true), loop);
  ASSERT_EQ(recovered.summary.recoveries.size(), 1u);
  double early_error = 0.0;
  for (std::size_t i = 0; i < 400; ++i) {
    early_error += (recovered.T_world_body[i].translation() - c.gt[i].translation()).norm() / 400;
  }
  EXPECT_LT(early_error, 1.0);
  // Across the break only the priors place frames 0..399: every one of the captured
  // hypothesis's there is taken over.
  auto priorsBefore400 = [](const FusionResult& r) {
    return std::count_if(r.summary.prior_frames.begin(), r.summary.prior_frames.end(),
                         [](std::size_t frame) { return frame < 400; });
  };
  EXPECT_GT(priorsBefore400(captured), 20);
  EXPECT_EQ(priorsBefore400(recovered), priorsBefore400(captured));
  // The burst's priors, which the captured hypothesis took, are not.
  auto burstPriors = [](const FusionResult& r) {
    return std::count_if(r.summary.prior_frames.begin(), r.summary.prior_frames.end(),
                         [](std::size_t frame) { return frame >= 400 && frame < 650; });
  };
  EXPECT_GT(burstPriors(captured), 20);
  EXPECT_EQ(burstPriors(recovered), 0);
  // The break is still reported, and the loop closure reaching back before the challenger
  // joined is applied by the winner.
  EXPECT_EQ(recovered.summary.odometry_breaks, std::vector<std::size_t>{400});
  EXPECT_EQ(recovered.summary.loop_closures, 1u);
  EXPECT_EQ(recovered.summary.loop_closures_unused, 0u);
  EXPECT_LT(c.ate(recovered.T_world_body), 0.5 * c.ate(captured.T_world_body));
  for (std::size_t i = 700; i < c.n; i += 50) {
    EXPECT_LT((recovered.T_world_body[i].translation() - c.gt[i].translation()).norm(), 2.0) << i;
  }
}

TEST(Recovery, AChallengerFromABurstInTheMiddleIsDroppedAndChangesNothing) {
  const BurstCase c(350, 560);
  const FusionResult single = run(c, shortRecovery(false));
  const FusionResult challenged = run(c, shortRecovery(true));
  EXPECT_GE(challenged.summary.challenges, 1u);
  EXPECT_TRUE(challenged.summary.recoveries.empty());
  ASSERT_EQ(challenged.T_world_body.size(), single.T_world_body.size());
  for (std::size_t i = 0; i < c.n; ++i) {
    ASSERT_EQ(challenged.T_world_body[i].matrix(), single.T_world_body[i].matrix()) << i;
  }
  EXPECT_LT(c.ate(challenged.T_world_body), 1.5);
}

TEST(Recovery, NeedsAStrategyPerHypothesis) {
  // Given one strategy instance, the pipeline cannot start a challenger.
  const BurstCase c(0, 200);
  const FusionConfig config = shortRecovery(true);
  FusionPipeline pipeline(config.fusion, makeStrategy(config), c.source());
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  const FusionResult result = pipeline.finish();
  EXPECT_EQ(result.summary.challenges, 0u);
  EXPECT_GT(c.ate(result.T_world_body), 8.0);
}

TEST(Recovery, NotWithTheGroundTruthAnchor) {
  const BurstCase c(350, 560);
  FusionConfig config = shortRecovery(true);
  config.fusion.anchor_mode = AnchorMode::kGroundTruthFirst;
  FusionPipeline pipeline = makeFusionPipeline(config, c.source(), c.gt[0]);
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  EXPECT_EQ(pipeline.finish().summary.challenges, 0u);
}

TEST(Recovery, AnScrSourceThatThrowsDuringAChallengeReachesTheCallerAndTheRunGoesOn) {
  // The burst in the middle starts a challenge near frame 420; the source fails once at
  // frame 470. The caller sees the exception, the frame is asked again with the next one, and
  // the result has every frame, as without the failure.
  const BurstCase c(350, 560);
  const FusionResult reference = run(c, shortRecovery(true));
  FusionPipeline pipeline =
      makeFusionPipeline(shortRecovery(true), testing::failingOnceAt(c.scr, 470));
  EXPECT_EQ(testing::addFramesCountingFailures(pipeline, c.slam), 1u);
  const FusionResult result = pipeline.finish();
  ASSERT_EQ(result.T_world_body.size(), c.n);
  EXPECT_GE(result.summary.challenges, 1u);
  EXPECT_EQ(result.summary.scr_queries, c.n);
  EXPECT_NEAR(c.ate(result.T_world_body), c.ate(reference.T_world_body), 0.05);
}

TEST(Recovery, ValidatesItsParameters) {
  RecoveryParams p;
  EXPECT_NO_THROW(p.validate());
  p.window_frames = 0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = RecoveryParams{};
  p.decision_frames = p.window_frames - 1;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = RecoveryParams{};
  p.win_ratio = std::nan("");
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = RecoveryParams{};
  p.win_margin = -1;
  EXPECT_THROW(p.validate(), InvalidArgument);
  for (double quantile : {0.0, 1.0, std::nan("")}) {
    p = RecoveryParams{};
    p.adopt_quantile = quantile;
    EXPECT_THROW(p.validate(), InvalidArgument) << quantile;
  }
}

}  // namespace
}  // namespace lcl::frontends
