// FusionPipeline on short synthetic cases: fused better than both inputs, late priors, anchor
// estimation robust to wrong first SCR poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "failing_source.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "synthetic_stream.hpp"

namespace lcl::frontends {
namespace {

using testing::SyntheticStream;

/// A 600-frame drive with turns, a drifting SLAM (a small yaw bias per frame) and SCR poses
/// with independent 0.5 m / 0.02 rad noise; frames [start, start + burst) get SCR poses 8 m off.
struct Case {
  std::vector<SE3> gt;
  std::vector<SE3> slam;
  std::vector<ScrMeasurement> scr;
};

Case makeCase(std::size_t n, std::size_t burst_start, std::size_t burst_len) {
  std::vector<double> yaw_rate(n, 0.0);
  for (std::size_t j = 150; j < 170; ++j) yaw_rate[j] = M_PI / 40;
  for (std::size_t j = 400; j < 420; ++j) yaw_rate[j] = -M_PI / 40;
  Case c;
  c.gt = SyntheticStream::drive(n, 1.0, yaw_rate);
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  SE3 T_odom_body;
  Vector6 shared = Vector6::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      Vector6 drift;
      drift << 0, 0, 0.00015, 0.003, 0, 0;  // SLAM drift: yaw bias and scale error
      T_odom_body = T_odom_body * c.gt[i - 1].between(c.gt[i]) * SE3::Exp(drift);
    }
    c.slam.push_back(T_odom_body);
    // SCR error as in real SCR output: mostly shared by neighbouring frames (AR(1), 0.5 m and
    // 0.03 rad per axis) plus a small independent part.
    Vector6 step;
    step << 0.03 * unit(rng), 0.03 * unit(rng), 0.03 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng),
        0.5 * unit(rng);
    shared = 0.98 * shared + std::sqrt(1.0 - 0.98 * 0.98) * step;
    Vector6 noise = shared;
    noise.head<3>() += 0.002 * Vector3(unit(rng), unit(rng), unit(rng));
    noise.tail<3>() += 0.05 * Vector3(unit(rng), unit(rng), unit(rng));
    if (i >= burst_start && i < burst_start + burst_len) noise << 0, 0, 0.2, 8.0, -3.0, 0;
    c.scr.push_back({c.gt[i] * SE3::Exp(noise), ScrFit{{}, 0.7, 0.5, 3000}});
  }
  return c;
}

double ate(const std::vector<SE3>& est, const std::vector<SE3>& gt) {
  double sum = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    sum += (est[i].translation() - gt[i].translation()).norm();
  }
  return sum / static_cast<double>(gt.size());
}

FusionResult run(const Case& c, FusionConfig config, std::optional<SE3> first = std::nullopt) {
  FusionPipeline pipeline(
      config.fusion, makeStrategy(config),
      [&](std::size_t i) { return std::optional<ScrMeasurement>(c.scr[i]); }, first);
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  return pipeline.finish();
}

TEST(FusionPipeline, DenseFusionBeatsBothInputs) {
  const Case c = makeCase(600, 300, 15);
  FusionConfig config;
  const FusionResult result = run(c, config);
  ASSERT_EQ(result.T_world_body.size(), 600u);
  std::vector<SE3> scr_poses, slam_in_world;
  for (std::size_t i = 0; i < 600; ++i) {
    scr_poses.push_back(c.scr[i].T_world_body);
    slam_in_world.push_back(c.gt[0] * c.slam[0].inverse() * c.slam[i]);
  }
  const double fused = ate(result.T_world_body, c.gt);
  EXPECT_LT(fused, ate(scr_poses, c.gt));
  EXPECT_LT(fused, 0.5 * ate(slam_in_world, c.gt));
  // None of the 8 m burst poses may survive the gate and the re-check.
  for (std::size_t i = 300; i < 315; ++i) {
    EXPECT_LT((result.T_world_body[i].translation() - c.gt[i].translation()).norm(), 1.5) << i;
  }
  EXPECT_LT(result.summary.scr_priors_inserted - result.summary.scr_priors_retracted, 600u - 15u);
  EXPECT_EQ(result.summary.scr_queries, 600u);
  EXPECT_EQ(result.summary.frame_ms.size(), 600u);
}

TEST(FusionPipeline, LatePriorsFromCentredWindowsReachPastPoses) {
  // Interval 50 with a window-mean filter of 21 frames: each decision comes 10 frames late;
  // the priors still correct the SLAM drift. The last interval frames are decided in finish().
  const Case c = makeCase(600, 0, 0);
  FusionConfig config;
  config.strategy = StrategyKind::kInterval;
  config.interval_frames = 50;
  config.window_mean = WindowFilterParams{21, 3.0, 0.2};
  config.fusion.anchor_mode = AnchorMode::kGroundTruthFirst;
  const FusionResult result = run(c, config, c.gt[0]);
  ASSERT_EQ(makeStrategy(config).delay(), 10u);

  EXPECT_GE(result.summary.scr_priors_inserted, 10u)
      << (result.summary.rejections.empty() ? "" : result.summary.rejections[0].first);
  std::vector<SE3> slam_in_world;
  for (const SE3& T : c.slam) slam_in_world.push_back(c.gt[0] * c.slam[0].inverse() * T);
  EXPECT_LT(ate(result.T_world_body, c.gt), 0.3 * ate(slam_in_world, c.gt));
}

TEST(FusionPipeline, AnchorEstimateIsRobustToWrongFirstScrPoses) {
  // The first 40 frames are a burst of confident wrong SCR poses (8 m, 0.2 rad off). Samples
  // are 15 frames apart, so only 3 of the 8 fall into the burst.
  const Case c = makeCase(600, 0, 40);
  FusionConfig config;
  const FusionResult result = run(c, config);
  const SE3 T_world_odom_true = c.gt[0] * c.slam[0].inverse();
  EXPECT_LT((result.summary.T_world_odom.translation() - T_world_odom_true.translation()).norm(),
            2.0);  // as good as the (correlated) SCR error allows; the burst is 8 m off
  EXPECT_LT(ate(result.T_world_body, c.gt), 1.0)
      << result.summary.T_world_odom << " priors " << result.summary.scr_priors_inserted;
}

/// A closed square, 4 x 100 frames at 1 m with four 90-degree left turns, back at the start,
/// and a SLAM drifting about 8 m by the end. Fused with SLAM only (strategy none, ground-truth
/// anchor) and optionally a loop closure from the last frame to the first with the true
/// relative pose (1 cm / 0.01 rad).
struct Square {
  static constexpr std::size_t n = 401;
  std::vector<SE3> gt, slam;
  FusionConfig config;

  Square() {
    std::vector<double> yaw_rate(n, 0.0);
    for (std::size_t corner : {100, 200, 300, 400}) {
      for (std::size_t j = corner - 10; j < corner; ++j) yaw_rate[j] = M_PI / 20;
    }
    gt = SyntheticStream::drive(n, 1.0, yaw_rate);
    slam = {SE3()};
    Vector6 drift;
    drift << 0, 0, 0.0003, 0.004, 0, 0;
    for (std::size_t i = 1; i < n; ++i)
      slam.push_back(slam.back() * gt[i - 1].between(gt[i]) * SE3::Exp(drift));
    config.strategy = StrategyKind::kNone;
    config.fusion.anchor_mode = AnchorMode::kGroundTruthFirst;
  }
  FusionPipeline pipeline() const {
    return FusionPipeline(
        config.fusion, makeStrategy(config),
        [](std::size_t) { return std::optional<ScrMeasurement>(); }, gt[0]);
  }
  void addLoop(FusionPipeline& p) const {
    p.addLoopClosure(0, n - 1, gt[0].between(gt[n - 1]), Matrix6::Identity() * 1e4);
  }
  double endError(const FusionResult& r) const {
    return (r.T_world_body.back().translation() - gt.back().translation()).norm();
  }
};

TEST(FusionPipeline, ALoopClosureRemovesTheDriftAroundTheLoop) {
  // Given before the frames arrive. The drift is 800 sigmas of the loop's own noise: the
  // pipeline's Huber kernel still closes it (LoopClosureFactor's Cauchy default left it at
  // 5.1 m).
  const Square sq;
  ASSERT_LT(sq.gt.back().translation().norm(), 5.0);  // closed up to the corner arcs
  FusionPipeline open_pipeline = sq.pipeline();
  for (const SE3& T : sq.slam) open_pipeline.addFrame(T);
  const FusionResult open = open_pipeline.finish();
  FusionPipeline closed_pipeline = sq.pipeline();
  sq.addLoop(closed_pipeline);
  for (const SE3& T : sq.slam) closed_pipeline.addFrame(T);
  const FusionResult closed = closed_pipeline.finish();
  EXPECT_GT(sq.endError(open), 5.0);
  EXPECT_LT(sq.endError(closed), 0.1 * sq.endError(open));
  EXPECT_LT(ate(closed.T_world_body, sq.gt), 0.5 * ate(open.T_world_body, sq.gt));
  EXPECT_EQ(closed.summary.loop_closures, 1u);
  EXPECT_EQ(open.summary.loop_closures, 0u);
}

TEST(FusionPipeline, ALoopClosureGivenAfterItsFramesIsApplied) {
  const Square sq;
  FusionPipeline before = sq.pipeline();
  sq.addLoop(before);
  for (const SE3& T : sq.slam) before.addFrame(T);
  FusionPipeline after = sq.pipeline();
  for (const SE3& T : sq.slam) after.addFrame(T);
  sq.addLoop(after);  // both frames are in: applied by finish()
  const FusionResult a = before.finish();
  const FusionResult b = after.finish();
  EXPECT_EQ(b.summary.loop_closures, 1u);
  EXPECT_LT(sq.endError(b), 0.1);
  EXPECT_NEAR(sq.endError(b), sq.endError(a), 1e-3);
}

TEST(FusionPipeline, ALoopClosureNamingAFrameThatNeverArrivesIsCountedUnused) {
  const Square sq;
  FusionPipeline pipeline = sq.pipeline();
  std::vector<std::string> lines;
  pipeline.setLogger([&lines](const std::string& line) { lines.push_back(line); });
  pipeline.addLoopClosure(0, 5000, SE3(), Matrix6::Identity());
  for (const SE3& T : sq.slam) pipeline.addFrame(T);
  const FusionResult r = pipeline.finish();
  EXPECT_EQ(r.summary.loop_closures, 0u);
  EXPECT_EQ(r.summary.loop_closures_unused, 1u);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("never arrived"), std::string::npos) << lines.back();
}

TEST(FusionPipeline, RejectsBadLoopClosuresAndFramesAndCarriesOn) {
  const Square sq;
  FusionPipeline clean = sq.pipeline();
  FusionPipeline dirty = sq.pipeline();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Matrix6 indefinite = Matrix6::Identity();
  indefinite(3, 3) = -1;
  Matrix6 asymmetric = Matrix6::Identity();
  asymmetric(0, 5) = 0.5;
  EXPECT_THROW(dirty.addLoopClosure(2, 5, SE3(SO3(), Vector3(nan, 0, 0)), Matrix6::Identity()),
               InvalidArgument);
  EXPECT_THROW(dirty.addLoopClosure(2, 5, SE3(), indefinite), InvalidArgument);
  EXPECT_THROW(dirty.addLoopClosure(2, 5, SE3(), asymmetric), InvalidArgument);
  EXPECT_THROW(dirty.addLoopClosure(2, 5, SE3(), Matrix6::Identity() * nan), InvalidArgument);
  EXPECT_THROW(dirty.addLoopClosure(3, 3, SE3(), Matrix6::Identity()), InvalidArgument);
  for (std::size_t i = 0; i < sq.slam.size(); ++i) {
    if (i == 7) {
      try {
        dirty.addFrame(SE3(SO3(), Vector3(0, nan, 0)));
        ADD_FAILURE() << "a pose that is not finite was taken";
      } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("frame 7 "), std::string::npos) << e.what();
      }
    }
    dirty.addFrame(sq.slam[i]);
    clean.addFrame(sq.slam[i]);
  }
  const FusionResult a = clean.finish();
  const FusionResult b = dirty.finish();
  ASSERT_EQ(b.T_world_body.size(), sq.slam.size());
  EXPECT_EQ(b.summary.loop_closures, 0u);
  for (std::size_t i = 0; i < sq.slam.size(); ++i) {
    EXPECT_TRUE(b.T_world_body[i].isApprox(a.T_world_body[i], 0.0)) << i;
  }
}

TEST(FusionPipeline, AnUpdateThatThrowsDropsItsLoopAndTheRunGoesOn) {
  // Finite and positive definite, so addLoopClosure takes it; its square goes past the
  // largest double in the smoother. The update that takes it is the replay of the frames
  // buffered for the anchor, which has to be made again with the next frame.
  const Case c = makeCase(600, 0, 0);
  FusionConfig config;
  FusionPipeline pipeline(config.fusion, makeStrategy(config),
                          [&](std::size_t i) { return std::optional<ScrMeasurement>(c.scr[i]); });
  pipeline.addLoopClosure(2, 5, c.gt[2].between(c.gt[5]), Matrix6::Identity() * 1e308);
  std::size_t failures = 0;
  for (const SE3& T : c.slam) {
    try {
      pipeline.addFrame(T);
    } catch (const Error&) {
      ++failures;
    }
  }
  const FusionResult r = pipeline.finish();
  EXPECT_EQ(failures, 1u);
  EXPECT_EQ(r.summary.loop_closures_rejected, 1u);
  EXPECT_EQ(r.summary.loop_closures, 0u);
  ASSERT_EQ(r.T_world_body.size(), 600u);
  EXPECT_LT(ate(r.T_world_body, c.gt), 1.0);
  EXPECT_FALSE(r.summary.prior_frames.empty());
}

TEST(FusionPipeline, AnScrSourceThatThrowsInTheAnchorReplayCostsOneDecision) {
  // The world frame is found at frame 105 and frames 0..105 are replayed; the source fails
  // once there, at frame 50. The exception reaches the caller, and the run goes on: every
  // frame's step runs once, the source is asked for frame 50 again, one decision is lost.
  const Case c = makeCase(600, 300, 15);
  FusionConfig config;
  const FusionResult reference = run(c, config);
  FusionPipeline pipeline(config.fusion, makeStrategy(config), testing::failingOnceAt(c.scr, 50));
  EXPECT_EQ(testing::addFramesCountingFailures(pipeline, c.slam), 1u);
  const FusionResult r = pipeline.finish();
  ASSERT_EQ(r.T_world_body.size(), c.slam.size());
  EXPECT_EQ(r.summary.scr_queries, c.slam.size());
  std::size_t decided = 0, decided_reference = 0;
  for (const auto& [name, count] : r.summary.rejections) decided += count;
  for (const auto& [name, count] : reference.summary.rejections) decided_reference += count;
  decided += r.summary.scr_priors_inserted;
  decided_reference += reference.summary.scr_priors_inserted;
  EXPECT_EQ(decided + 1, decided_reference);
  EXPECT_NEAR(ate(r.T_world_body, c.gt), ate(reference.T_world_body, c.gt), 0.05);
}

TEST(FusionPipeline, AnScrPoseThatIsNotFiniteCountsAsMissing) {
  Case c = makeCase(600, 0, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 200; i < 210; ++i) c.scr[i].T_world_body = SE3(SO3(), Vector3(nan, 0, 0));
  c.scr[220].fit->inlier_ratio = nan;  // fit statistics out of range: the same
  FusionConfig config;
  FusionPipeline pipeline(config.fusion, makeStrategy(config),
                          [&](std::size_t i) { return std::optional<ScrMeasurement>(c.scr[i]); });
  std::size_t ignored = 0;
  pipeline.setLogger([&ignored](const std::string& line) {
    if (line.find("SCR measurement ignored") != std::string::npos) ++ignored;
  });
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  const FusionResult r = pipeline.finish();
  EXPECT_EQ(ignored, 11u);
  ASSERT_GT(r.summary.prior_frames.size(), 50u);
  for (std::size_t frame : r.summary.prior_frames) {
    EXPECT_FALSE(frame >= 200 && frame < 210) << frame;
    EXPECT_NE(frame, 220u);
  }
  EXPECT_LT(ate(r.T_world_body, c.gt), 1.0);
}

// A SLAM failure: from frame 300 on its poses are 50 m off (a relocalization jump). The step
// is a break, its factor is loosened, and the SCR priors bring the estimate back at once.
TEST(FusionPipeline, ASlamJumpIsABreakThatTheScrPriorsBridge) {
  Case c = makeCase(600, 0, 0);
  const SE3 jump(SO3(), Vector3(50.0, 0.0, 0.0));
  for (std::size_t i = 300; i < c.slam.size(); ++i) c.slam[i] = jump * c.slam[i];
  std::vector<std::string> lines;
  FusionConfig config;
  FusionPipeline pipeline(config.fusion, makeStrategy(config),
                          [&](std::size_t i) { return std::optional<ScrMeasurement>(c.scr[i]); });
  pipeline.setLogger([&lines](const std::string& line) { lines.push_back(line); });
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  const FusionResult r = pipeline.finish();
  EXPECT_EQ(r.summary.odometry_breaks, std::vector<std::size_t>{300});
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& line) {
                            return line.find("odometry break at frame 300") != std::string::npos;
                          }),
            1);
  const std::vector<SE3> after(r.T_world_body.begin() + 310, r.T_world_body.end());
  const std::vector<SE3> gt_after(c.gt.begin() + 310, c.gt.end());
  EXPECT_LT(ate(after, gt_after), 1.0);
  EXPECT_LT(ate(r.T_world_body, c.gt), 1.0);

  // A jump before the world frame is found: the anchor drops its samples from before the
  // break (they propose another T_world_odom), and the frames before it are placed too.
  Case early = makeCase(600, 0, 0);
  for (std::size_t i = 40; i < early.slam.size(); ++i) early.slam[i] = jump * early.slam[i];
  std::vector<std::string> early_lines;
  FusionPipeline early_pipeline(config.fusion, makeStrategy(config), [&](std::size_t i) {
    return std::optional<ScrMeasurement>(early.scr[i]);
  });
  early_pipeline.setLogger(
      [&early_lines](const std::string& line) { early_lines.push_back(line); });
  for (const SE3& T : early.slam) early_pipeline.addFrame(T);
  const FusionResult early_result = early_pipeline.finish();
  EXPECT_EQ(early_result.summary.odometry_breaks, std::vector<std::size_t>{40});
  EXPECT_NE(std::find_if(early_lines.begin(), early_lines.end(),
                         [](const std::string& line) {
                           return line.find(
                                      "anchor: odometry break at frame 40; the 3 SCR "
                                      "samples before it are dropped") != std::string::npos;
                         }),
            early_lines.end());
  EXPECT_LT(ate(early_result.T_world_body, early.gt), 1.0);
  const std::vector<SE3> before(early_result.T_world_body.begin(),
                                early_result.T_world_body.begin() + 40);
  EXPECT_LT(ate(before, std::vector<SE3>(early.gt.begin(), early.gt.begin() + 40)), 2.0);

  // The same stream without the break check (thresholds above the jump) follows the jump.
  config.fusion.odometry.max_step_m = 100.0;
  const FusionResult unchecked = run(c, config);
  EXPECT_TRUE(unchecked.summary.odometry_breaks.empty());
  EXPECT_GT(
      ate(std::vector<SE3>(unchecked.T_world_body.begin() + 310, unchecked.T_world_body.end()),
          gt_after),
      10.0);
}

std::string finishError(const Case& c, const std::function<bool(std::size_t)>& has_scr,
                        const std::function<SE3(std::size_t)>& scr_pose) {
  FusionConfig config;
  FusionPipeline pipeline(config.fusion, makeStrategy(config), [&](std::size_t i) {
    return has_scr(i) ? std::optional<ScrMeasurement>(ScrMeasurement{scr_pose(i), std::nullopt})
                      : std::nullopt;
  });
  for (const SE3& T : c.slam) pipeline.addFrame(T);
  try {
    pipeline.finish();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Without a world frame the error says why: too few samples, or samples that never agree.
// SCR at a third of the LiDAR rate, on frames 1, 4, 7, ...: no multiple of the anchor's sample
// spacing (15) or of the interval (60) has a pose, so each takes the next frame with one.
TEST(FusionPipeline, ScrAtALowerRateThanTheLidarStillAnchorsAndPlacesSparsePriors) {
  const Case c = makeCase(600, 0, 0);
  const auto run_third_rate = [&](int retry_frames) {
    FusionConfig config;
    config.strategy = StrategyKind::kInterval;
    config.interval_frames = 60;
    config.scr_retry_frames = retry_frames;
    FusionPipeline pipeline(config.fusion, makeStrategy(config), [&](std::size_t i) {
      return i % 3 == 1 ? std::optional<ScrMeasurement>(c.scr[i]) : std::nullopt;
    });
    for (const SE3& T : c.slam) pipeline.addFrame(T);
    return pipeline.finish();
  };
  const FusionResult retried = run_third_rate(10);
  const std::vector<std::size_t>& frames = retried.summary.prior_frames;
  // The anchor's samples are frames 1, 16, ..., 106; the interval's after them 121, ..., 541.
  for (std::size_t k = 2; k < 10; ++k) {
    EXPECT_NE(std::find(frames.begin(), frames.end(), 60 * k + 1), frames.end()) << 60 * k + 1;
  }
  EXPECT_GT(retried.summary.scr_queries_without_pose, 0u);
  EXPECT_LT(retried.summary.scr_queries_without_pose, retried.summary.scr_queries);
  const FusionResult dropped = run_third_rate(0);
  EXPECT_LE(
      *std::max_element(dropped.summary.prior_frames.begin(), dropped.summary.prior_frames.end()),
      106u);
  EXPECT_LT(ate(retried.T_world_body, c.gt), 0.5 * ate(dropped.T_world_body, c.gt));
}

// With a query budget of 5 % the localizer is asked at most once per 20 frames received, at
// every frame; the anchor's 8 samples come first regardless, and the strategy's selections wait
// until the frames have paid for them. With the dense strategy most selections are rejected
// for it, and the priors the budget allows still beat the SLAM drift.
TEST(FusionPipeline, AQueryBudgetBoundsTheScrRequestsAtEveryFrame) {
  const Case c = makeCase(600, 0, 0);
  FusionConfig config;
  config.fusion.max_query_fraction = 0.05;
  std::size_t asked = 0;
  FusionPipeline pipeline(config.fusion, makeStrategy(config), [&](std::size_t i) {
    ++asked;
    return std::optional<ScrMeasurement>(c.scr[i]);
  });
  const std::size_t anchor_samples = 8;
  for (std::size_t i = 0; i < c.slam.size(); ++i) {
    pipeline.addFrame(c.slam[i]);
    const auto paid = static_cast<std::size_t>(0.05 * static_cast<double>(i + 1) + 1e-9);
    ASSERT_LE(asked, std::max(anchor_samples, paid)) << "frame " << i;
    // The anchor's samples (frames 0, 15, ..., 105) are taken before the frames pay for them.
    if (i == 105) {
      EXPECT_EQ(asked, anchor_samples);
    }
  }
  const FusionResult result = pipeline.finish();
  EXPECT_EQ(result.summary.scr_queries, asked);
  // 5 % of 600 is 30: used up, but for less than the 11-frame motion-consistency window that a
  // selection must be able to pay for with itself.
  EXPECT_LE(asked, 30u);
  EXPECT_GT(asked, 30u - 11u);
  std::size_t over_budget = 0;
  for (const auto& [filter, count] : result.summary.rejections) {
    if (filter == "query_budget") over_budget = count;
  }
  EXPECT_GT(over_budget, 500u);
  std::vector<SE3> slam_in_world;
  for (const SE3& T : c.slam) slam_in_world.push_back(c.gt[0] * c.slam[0].inverse() * T);
  EXPECT_LT(ate(result.T_world_body, c.gt), 0.5 * ate(slam_in_world, c.gt));
}

// The odometry's translation sigma: a floor and 5 % of the step, summed in quadrature.
TEST(FusionPipeline, OdometryTranslationSigmaGrowsWithTheStep) {
  OdometryNoiseParams odometry;
  EXPECT_DOUBLE_EQ(odometryTranslationSigma(odometry, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(odometryTranslationSigma(odometry, 1.0), std::hypot(0.01, 0.05));
  EXPECT_DOUBLE_EQ(odometryTranslationSigma(odometry, 3.0), std::hypot(0.01, 0.15));
  odometry.translation_sigma_per_m = 0.0;
  EXPECT_DOUBLE_EQ(odometryTranslationSigma(odometry, 3.0), 0.01);
  odometry.translation_sigma_per_m = -0.01;
  EXPECT_THROW(odometry.validate(), InvalidArgument);
}

TEST(FusionPipeline, NoAnchorSaysWhy) {
  const Case c = makeCase(600, 0, 0);
  const std::string few = finishError(
      c, [](std::size_t i) { return i == 3 || i == 30; },
      [&](std::size_t i) { return c.scr[i].T_world_body; });
  EXPECT_NE(few.find("over 600 frames: 2 SCR samples (one every 15 frames), and the "
                     "estimate needs 8"),
            std::string::npos)
      << few;
  // Every SCR pose somewhere else, 100 m apart: no two agree.
  const std::string scattered = finishError(
      c, [](std::size_t) { return true; },
      [](std::size_t i) { return SE3(SO3(), Vector3(100.0 * static_cast<double>(i), 0.0, 0.0)); });
  EXPECT_NE(scattered.find("no 8 consecutive of its 40 SCR samples had 4 that agree within 3 m "
                           "and 0.15 rad (SCR poses of another body"),
            std::string::npos)
      << scattered;
}

TEST(FusionPipeline, GroundTruthAnchorNeedsTheFirstPose) {
  FusionConfig config;
  config.fusion.anchor_mode = AnchorMode::kGroundTruthFirst;
  EXPECT_THROW(FusionPipeline(config.fusion, makeStrategy(config),
                              [](std::size_t) { return std::optional<ScrMeasurement>(); }),
               InvalidArgument);
}

TEST(FusionPipeline, FailsClearlyWithoutAnyScrPose) {
  FusionConfig config;
  FusionPipeline pipeline(config.fusion, makeStrategy(config),
                          [](std::size_t) { return std::optional<ScrMeasurement>(); });
  for (int i = 0; i < 50; ++i) pipeline.addFrame(SE3());
  EXPECT_THROW(pipeline.finish(), Error);
}

}  // namespace
}  // namespace lcl::frontends
