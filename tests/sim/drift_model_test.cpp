#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/drift_model.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "test_trajectories.hpp"

namespace lcl::sim {
namespace {

DriftParams noDrift() {
  DriftParams p;
  p.scale_bias = 0.0;
  p.scale_walk_per_sqrt_m = 0.0;
  p.yaw_bias_rad_per_m = 0.0;
  p.yaw_walk_rad_per_m_per_sqrt_m = 0.0;
  p.translation_noise_m_per_sqrt_m = 0.0;
  p.rotation_noise_rad_per_sqrt_m = 0.0;
  return p;
}

TEST(DriftModel, StartsAtIdentityWithTheGroundTruthTimes) {
  Trajectory gt = testing::cityDrive(500);
  for (StampedPose& p : gt)
    p.T_ref_body = SE3(SO3::Exp(Vector3(0.1, 0.2, 0.3)), Vector3(5, 6, 7)) * p.T_ref_body;
  const Trajectory odom = simulateDrift(gt, DriftParams{});
  ASSERT_EQ(odom.size(), gt.size());
  EXPECT_TRUE(odom.front().T_ref_body.isApprox(SE3(), 0.0));
  for (std::size_t k = 0; k < gt.size(); ++k) EXPECT_EQ(odom[k].t, gt[k].t);
}

TEST(DriftModel, SameSeedSameOutputOtherSeedOtherOutput) {
  const Trajectory gt = testing::cityDrive(800);
  DriftParams p;
  p.seed = 7;
  const Trajectory a = simulateDrift(gt, p);
  const Trajectory b = simulateDrift(gt, p);
  p.seed = 8;
  const Trajectory c = simulateDrift(gt, p);
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_TRUE(a[k].T_ref_body.isApprox(b[k].T_ref_body, 0.0)) << k;
  }
  EXPECT_GT((a.back().T_ref_body.translation() - c.back().T_ref_body.translation()).norm(), 1e-3);
}

TEST(DriftModel, WithoutDriftReproducesTheGroundTruthMotion) {
  Trajectory gt = testing::cityDrive(1000);
  for (StampedPose& p : gt)
    p.T_ref_body = SE3(SO3::Exp(Vector3(0.0, 0.0, 1.0)), Vector3(3, 4, 0)) * p.T_ref_body;
  const Trajectory odom = simulateDrift(gt, noDrift());
  const Trajectory expected = rebaseToIdentity(gt);
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_TRUE(odom[k].T_ref_body.isApprox(expected[k].T_ref_body, 1e-9)) << k;
  }
}

TEST(DriftModel, YawBiasTurnsTheHeadingInProportionToDistance) {
  const Trajectory gt = testing::cityDrive(2000);
  DriftParams p = noDrift();
  p.yaw_bias_rad_per_m = 1e-4;
  const Trajectory odom = simulateDrift(gt, p);
  const double distance = distanceTravelled(gt).back();
  // The trajectory turns about z only, so heading errors add up exactly.
  const double heading_error =
      gt.back().T_ref_body.rotation().between(odom.back().T_ref_body.rotation()).Log().z();
  EXPECT_NEAR(heading_error, p.yaw_bias_rad_per_m * distance, 1e-9);
}

TEST(DriftModel, ScaleBiasStretchesAStraightRun) {
  const Trajectory gt = testing::straightLine(1001, 0.5);
  DriftParams p = noDrift();
  p.scale_bias = 0.01;
  const Trajectory odom = simulateDrift(gt, p);
  EXPECT_NEAR(odom.back().T_ref_body.translation().x(), 500.0 * 1.01, 1e-9);
  EXPECT_NEAR(anchoredErrors(odom, gt).end_point_m, 5.0, 1e-9);
}

TEST(DriftModel, DriftGrowsWithDistanceTravelled) {
  // On a straight run scale errors grow linearly and yaw errors quadratically with distance
  // (on a winding route the errors of opposite legs partly cancel).
  const Trajectory gt = testing::straightLine(4001);
  const std::size_t quarter = gt.size() / 4;
  double error_quarter = 0.0, error_end = 0.0;
  constexpr int kSeeds = 20;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    DriftParams p;
    p.seed = static_cast<std::uint64_t>(seed);
    const Trajectory odom = simulateDrift(gt, p);
    const FrameErrors e = frameErrors(odom, rebaseToIdentity(gt));
    error_quarter += e.translation_m[quarter];
    error_end += e.translation_m.back();
  }
  EXPECT_GT(error_end, 4.0 * error_quarter);
  EXPECT_GT(error_end / kSeeds, 8.0);  // 4 km at 0.2 % scale error alone: 8 m
}

TEST(DriftModel, StandingStillDoesNotDrift) {
  const Trajectory gt = testing::cityDrive(600, 150, 200, 300);
  const Trajectory odom = simulateDrift(gt, DriftParams{});
  for (std::size_t k = 200; k < 300; ++k) {
    EXPECT_TRUE(odom[k].T_ref_body.isApprox(odom[199].T_ref_body, 1e-12)) << k;
  }
}

TEST(DriftModel, RejectsInvalidParamsAndInput) {
  const Trajectory gt = testing::cityDrive(10);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectInvalid = [&](DriftParams p, const char* field) {
    try {
      simulateDrift(gt, p);
      ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DriftParams p;
  p.scale_bias = -1.0;
  expectInvalid(p, "scale_bias");
  p = DriftParams{};
  p.yaw_bias_rad_per_m = nan;
  expectInvalid(p, "yaw_bias_rad_per_m");
  p = DriftParams{};
  p.translation_noise_m_per_sqrt_m = -0.1;
  expectInvalid(p, "translation_noise_m_per_sqrt_m");
  p = DriftParams{};
  p.rotation_noise_rad_per_sqrt_m = nan;
  expectInvalid(p, "rotation_noise_rad_per_sqrt_m");
  p = DriftParams{};
  p.scale_walk_per_sqrt_m = -1e-9;
  expectInvalid(p, "scale_walk_per_sqrt_m");
  p = DriftParams{};
  p.yaw_axis_body = Vector3(0.0, 0.0, 2.0);
  expectInvalid(p, "yaw_axis_body");
  EXPECT_THROW(simulateDrift(Trajectory{}, DriftParams{}), InvalidArgument);
}

}  // namespace
}  // namespace lcl::sim
