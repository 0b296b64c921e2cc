// FusionPipeline on short synthetic cases: fused better than both inputs, late priors, anchor
// estimation robust to wrong first SCR poses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

TEST(FusionPipeline, ALoopClosureRemovesTheDriftAroundTheLoop) {
  // A closed square, 4 x 100 frames at 1 m with four 90-degree left turns, back at the start.
  // SLAM only (strategy none, ground-truth anchor); the loop closure ties the last frame to the
  // first with the true relative pose (1 cm / 0.01 rad), given before the frames arrive. The
  // drift (about 8 m at the end) is 800 sigmas of the loop's own noise: the pipeline's Huber
  // kernel still closes it (LoopClosureFactor's Cauchy default left it at 4.3 m).
  const std::size_t n = 401;
  std::vector<double> yaw_rate(n, 0.0);
  for (std::size_t corner : {100, 200, 300, 400}) {
    for (std::size_t j = corner - 10; j < corner; ++j) yaw_rate[j] = M_PI / 20;
  }
  std::vector<SE3> gt = SyntheticStream::drive(n, 1.0, yaw_rate);
  ASSERT_LT(gt.back().translation().norm(), 5.0);  // closed up to the corner arcs
  std::vector<SE3> slam{SE3()};
  Vector6 drift;
  drift << 0, 0, 0.0003, 0.004, 0, 0;
  for (std::size_t i = 1; i < n; ++i)
    slam.push_back(slam.back() * gt[i - 1].between(gt[i]) * SE3::Exp(drift));
  FusionConfig config;
  config.strategy = StrategyKind::kNone;
  config.fusion.anchor_mode = AnchorMode::kGroundTruthFirst;
  auto fuse = [&](bool with_loop) {
    FusionPipeline pipeline(
        config.fusion, makeStrategy(config),
        [](std::size_t) { return std::optional<ScrMeasurement>(); }, gt[0]);
    if (with_loop) {
      pipeline.addLoopClosure(0, n - 1, gt[0].between(gt[n - 1]), Matrix6::Identity() * 1e4);
    }
    for (const SE3& T : slam) pipeline.addFrame(T);
    return pipeline.finish();
  };
  const FusionResult open = fuse(false);
  const FusionResult closed = fuse(true);
  const double open_end = (open.T_world_body.back().translation() - gt.back().translation()).norm();
  const double closed_end =
      (closed.T_world_body.back().translation() - gt.back().translation()).norm();
  EXPECT_GT(open_end, 5.0);
  EXPECT_LT(closed_end, 0.1 * open_end);
  EXPECT_LT(ate(closed.T_world_body, gt), 0.5 * ate(open.T_world_body, gt));
  EXPECT_EQ(closed.summary.loop_closures, 1u);
  EXPECT_EQ(open.summary.loop_closures, 0u);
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
