#include <gtest/gtest.h>

#include <cmath>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "test_trajectories.hpp"

namespace lcl::sim {
namespace {

TEST(TrajectoryError, FrameErrorsAreTranslationDistanceAndRotationAngle) {
  const Trajectory gt = testing::cityDrive(50);
  Trajectory est = gt;
  for (StampedPose& p : est) {
    p.T_ref_body = SE3(p.T_ref_body.rotation() * SO3::Exp(Vector3(0.0, 0.1, 0.0)),
                       p.T_ref_body.translation() + Vector3(3.0, 4.0, 0.0));
  }
  const ErrorStats stats = summarize(frameErrors(est, gt));
  EXPECT_EQ(stats.frames, gt.size());
  EXPECT_NEAR(stats.mean_translation_m, 5.0, 1e-12);
  EXPECT_NEAR(stats.median_translation_m, 5.0, 1e-12);
  EXPECT_NEAR(stats.rmse_translation_m, 5.0, 1e-12);
  EXPECT_NEAR(stats.mean_rotation_rad, 0.1, 1e-12);
  EXPECT_NEAR(stats.end_point_m, 5.0, 1e-12);
}

TEST(TrajectoryError, MaskSelectsFrames) {
  const Trajectory gt = testing::straightLine(4);
  Trajectory est = gt;
  est[1].T_ref_body = SE3(SO3(), est[1].T_ref_body.translation() + Vector3(0, 2, 0));
  est[3].T_ref_body = SE3(SO3(), est[3].T_ref_body.translation() + Vector3(0, 0, 6));
  const FrameErrors e = frameErrors(est, gt);
  const std::vector<bool> mask = {false, true, false, true};
  const ErrorStats stats = summarize(e, &mask);
  EXPECT_EQ(stats.frames, 2u);
  EXPECT_NEAR(stats.mean_translation_m, 4.0, 1e-12);
  EXPECT_NEAR(stats.median_translation_m, 4.0, 1e-12);
  EXPECT_NEAR(stats.max_translation_m, 6.0, 1e-12);
  const std::vector<bool> short_mask = {true};
  EXPECT_THROW(summarize(e, &short_mask), InvalidArgument);
}

TEST(TrajectoryError, AnchoredErrorOfTheRebasedGroundTruthIsZero) {
  Trajectory gt = testing::cityDrive(300);
  const SE3 T_world_start(SO3::Exp(Vector3(0.3, -0.2, 1.0)), Vector3(100, -50, 3));
  for (StampedPose& p : gt) p.T_ref_body = T_world_start * p.T_ref_body;
  const Trajectory odom = rebaseToIdentity(gt);
  EXPECT_TRUE(odom.front().T_ref_body.isApprox(SE3(), 0.0));
  const ErrorStats stats = anchoredErrors(odom, gt);
  EXPECT_LT(stats.max_translation_m, 1e-9);
  EXPECT_LT(stats.mean_rotation_rad, 1e-9);
}

TEST(TrajectoryError, DominantRotationAxisFindsTheYawAxisOfAnyBodyConvention) {
  Trajectory gt = testing::cityDrive(600);
  EXPECT_TRUE(dominantRotationAxis(gt).isApprox(Vector3::UnitZ()));
  // A KITTI-like camera body whose y axis points down: cityDrive's up axis (body z, the net
  // turning direction) is -y in it.
  const SE3 T_body_cam(SO3::Exp(Vector3(-M_PI / 2.0, 0.0, 0.0)), Vector3::Zero());
  for (StampedPose& p : gt) p.T_ref_body = p.T_ref_body * T_body_cam;
  EXPECT_TRUE(dominantRotationAxis(gt).isApprox(-Vector3::UnitY(), 1e-12))
      << dominantRotationAxis(gt).transpose();
  EXPECT_TRUE(dominantRotationAxis(testing::straightLine(5)).isApprox(Vector3::UnitZ()));
  EXPECT_THROW(dominantRotationAxis(testing::straightLine(1)), InvalidArgument);
}

TEST(TrajectoryError, DistanceTravelledAccumulatesSteps) {
  const std::vector<double> s = distanceTravelled(testing::straightLine(11, 0.5));
  ASSERT_EQ(s.size(), 11u);
  EXPECT_DOUBLE_EQ(s.front(), 0.0);
  EXPECT_NEAR(s.back(), 5.0, 1e-12);
}

TEST(TrajectoryError, RejectsMismatchedInput) {
  const Trajectory gt = testing::straightLine(5);
  EXPECT_THROW(frameErrors(testing::straightLine(4), gt), InvalidArgument);
  EXPECT_THROW(frameErrors(Trajectory{}, Trajectory{}), InvalidArgument);
  EXPECT_THROW(anchoredErrors(testing::straightLine(4), gt), InvalidArgument);
  EXPECT_THROW(rebaseToIdentity(Trajectory{}), InvalidArgument);
}

}  // namespace
}  // namespace lcl::sim
