#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/scr_error_model.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "scr_test_helpers.hpp"
#include "test_trajectories.hpp"

namespace lcl::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Mean realised ATE (m) and ARE (deg) of a profile over a few seeds on a long drive.
std::pair<double, double> realisedErrors(ScrErrorParams p, const Trajectory& gt, int seeds) {
  double ate = 0.0, are = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    p.seed = static_cast<std::uint64_t>(s);
    const ErrorStats stats = summarize(frameErrors(toTrajectory(simulateScr(gt, p)), gt));
    ate += stats.mean_translation_m / seeds;
    are += stats.mean_rotation_rad / kDeg / seeds;
  }
  return {ate, are};
}

TEST(ScrErrorModel, SameSeedSameOutputOtherSeedOtherOutput) {
  const Trajectory gt = testing::cityDrive(1500);
  ScrErrorParams p = sglocProfile();
  p.seed = 3;
  const ScrSimResult a = simulateScr(gt, p);
  const ScrSimResult b = simulateScr(gt, p);
  p.seed = 4;
  const ScrSimResult c = simulateScr(gt, p);
  ASSERT_EQ(a.frames.size(), gt.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_TRUE(a.frames[k].T_world_body.isApprox(b.frames[k].T_world_body, 0.0)) << k;
    EXPECT_EQ(a.frames[k].inlier_ratio, b.frames[k].inlier_ratio);
    EXPECT_EQ(a.frames[k].inlier_rmse_m, b.frames[k].inlier_rmse_m);
    EXPECT_EQ(a.frames[k].num_points, b.frames[k].num_points);
    EXPECT_EQ(a.frames[k].in_burst, b.frames[k].in_burst);
    EXPECT_EQ(a.frames[k].t, gt[k].t);
    if (!a.frames[k].T_world_body.isApprox(c.frames[k].T_world_body, 1e-6)) ++differing;
  }
  EXPECT_EQ(differing, gt.size());
}

TEST(ScrErrorModel, SglocProfileRealisesItsErrorLevel) {
  const auto [ate, are] = realisedErrors(sglocProfile(), testing::cityDrive(20000), 3);
  EXPECT_NEAR(ate, 1.7, 0.35);  // paper Table 1: 1.706 m
  EXPECT_NEAR(are, 4.0, 0.8);   // paper Table 1: 4.018 deg
}

TEST(ScrErrorModel, LightlocCrossProfileRealisesItsErrorLevel) {
  const auto [ate, are] = realisedErrors(lightlocCrossProfile(), testing::cityDrive(20000), 3);
  EXPECT_NEAR(ate, 12.8, 3.0);  // paper Table 6: 12.78 m
  EXPECT_NEAR(are, 10.1, 2.5);  // paper Table 6: 10.12 deg
}

TEST(ScrErrorModel, BurstsCoverTheProfileFractionInSeparateRuns) {
  const Trajectory gt = testing::cityDrive(5000);
  for (const ScrErrorParams& profile : {sglocProfile(), lightlocCrossProfile()}) {
    const ScrSimResult r = simulateScr(gt, profile);
    std::size_t flagged = 0;
    for (const ScrFrame& f : r.frames) flagged += f.in_burst ? 1 : 0;
    EXPECT_EQ(flagged, r.burst_frames);
    EXPECT_EQ(r.burst_frames,
              static_cast<std::size_t>(std::llround(profile.burst_fraction * gt.size())));
    const auto runs = testing::burstRuns(r);
    EXPECT_EQ(runs.size(), r.burst_count);
    std::size_t short_runs = 0;
    for (const auto& [begin, end] : runs) {
      EXPECT_LE(end - begin, static_cast<std::size_t>(profile.burst_max_frames));
      if (end - begin < static_cast<std::size_t>(profile.burst_min_frames)) ++short_runs;
    }
    EXPECT_LE(short_runs, 1u);  // only the length cut to hit the total exactly
    EXPECT_GE(r.burst_count, 3u);
  }
}

TEST(ScrErrorModel, EachBurstIsOneSelfConsistentWrongPlace) {
  const Trajectory gt = testing::cityDrive(5000);
  ScrErrorParams p = sglocProfile();
  p.white_rotation_sigma_rad = 0.0;
  p.white_translation_sigma_m = 0.0;
  const ScrSimResult r = simulateScr(gt, p);
  for (const auto& [begin, end] : testing::burstRuns(r)) {
    // One rigid offset for the whole burst: relative motions are the true ones...
    const SE3 T_wrong_world = r.frames[begin].T_world_body * gt[begin].T_ref_body.inverse();
    for (std::size_t k = begin; k < end; ++k) {
      EXPECT_TRUE(r.frames[k].T_world_body.isApprox(T_wrong_world * gt[k].T_ref_body, 1e-6)) << k;
    }
    // ...and the place is wrong by at least the minimum offset at the burst's middle.
    const std::size_t mid = (begin + end) / 2;
    const double error =
        (r.frames[mid].T_world_body.translation() - gt[mid].T_ref_body.translation()).norm();
    EXPECT_GE(error, p.burst_offset_min_m - 1e-9);
    EXPECT_LE(error, p.burst_offset_max_m + 1e-9);
  }
}

TEST(ScrErrorModel, NormalErrorIsSharedByNeighbouringFrames) {
  const Trajectory gt = testing::cityDrive(6000);
  const ScrSimResult r = simulateScr(gt, sglocProfile());
  // Position error vectors of consecutive normal frames: their difference is much smaller than
  // the error itself (the white part only), so most of the error is shared.
  double sum_sq_error = 0.0, sum_sq_change = 0.0;
  for (std::size_t k = 1; k < gt.size(); ++k) {
    if (r.frames[k].in_burst || r.frames[k - 1].in_burst) continue;
    const Vector3 e = r.frames[k].T_world_body.translation() - gt[k].T_ref_body.translation();
    const Vector3 e_prev =
        r.frames[k - 1].T_world_body.translation() - gt[k - 1].T_ref_body.translation();
    sum_sq_error += e.squaredNorm();
    sum_sq_change += (e - e_prev).squaredNorm();
  }
  EXPECT_LT(sum_sq_change, 0.5 * sum_sq_error);
}

}  // namespace
}  // namespace lcl::sim
