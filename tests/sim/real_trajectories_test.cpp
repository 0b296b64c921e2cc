// The error profiles and the drift model on the real trajectories of ../shared/data: the
// realised SCR errors must match the papers' levels there, not only on synthetic drives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "lcl/io/trajectory.hpp"
#include "lcl/sim/drift_model.hpp"
#include "lcl/sim/scr_error_model.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "shared_data.hpp"

namespace lcl::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string sharedFile(const std::string& relative) {
  return std::string(LCL_SHARED_DATA_DIR) + "/" + relative;
}

Trajectory load(const std::string& path) {
  Trajectory out;
  for (const io::StampedPose& p : io::readTrajectory(path)) out.push_back({p.t, p.T_world_body});
  return out;
}

TEST(RealTrajectories, SglocProfileOnKitti00) {
  const std::string path = sharedFile("kitti/gt/00.txt");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const Trajectory gt = load(path);
  ScrErrorParams p = sglocProfile();
  p.yaw_axis_body = dominantRotationAxis(gt);
  const ErrorStats stats = summarize(frameErrors(toTrajectory(simulateScr(gt, p)), gt));
  EXPECT_NEAR(stats.mean_translation_m, 1.7, 0.5);
  EXPECT_NEAR(stats.mean_rotation_rad / kDeg, 4.0, 1.0);
}

TEST(RealTrajectories, LightlocCrossProfileOnMulranDcc01) {
  const std::string path = sharedFile("mulran/DCC_01_gt.txt");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const Trajectory gt = load(path);
  ScrErrorParams p = lightlocCrossProfile();
  p.yaw_axis_body = dominantRotationAxis(gt);
  const ScrSimResult r = simulateScr(gt, p);
  const ErrorStats stats = summarize(frameErrors(toTrajectory(r), gt));
  EXPECT_NEAR(stats.mean_translation_m, 12.8, 4.0);
  EXPECT_NEAR(stats.mean_rotation_rad / kDeg, 10.1, 3.0);
  EXPECT_GT(static_cast<double>(r.burst_frames) / static_cast<double>(gt.size()), 0.4);
}

TEST(RealTrajectories, KittiYawAxisIsCameraMinusY) {
  const std::string path = sharedFile("kitti/gt/05.txt");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const Vector3 axis = dominantRotationAxis(load(path));
  EXPECT_NEAR(std::abs(axis.y()), 1.0, 1e-12) << axis.transpose();
}

TEST(RealTrajectories, RebasedSimpleOdometryAndSyntheticDriftOnKitti05) {
  const std::string gt_path = sharedFile("kitti/gt/05.txt");
  const std::string odom_path = sharedFile("kitti/simple/05.txt");
  LCL_SKIP_UNLESS_SHARED_FILE(gt_path);
  LCL_SKIP_UNLESS_SHARED_FILE(odom_path);
  const Trajectory gt = load(gt_path);
  // A window that does not start at the sequence start: both must be re-based there.
  const Trajectory gt_part(gt.begin() + 500, gt.end());
  const Trajectory odom_all = load(odom_path);
  const Trajectory real = rebaseToIdentity(Trajectory(odom_all.begin() + 500, odom_all.end()));
  EXPECT_TRUE(real.front().T_ref_body.isApprox(SE3(), 1e-12));
  const ErrorStats real_stats = anchoredErrors(real, gt_part);
  // SiMpLE is good but not perfect on KITTI 05 (about 2 m SE3-aligned ATE over the whole run).
  EXPECT_GT(real_stats.mean_translation_m, 0.1);
  EXPECT_LT(real_stats.mean_translation_m, 20.0);

  DriftParams drift;
  drift.yaw_axis_body = dominantRotationAxis(gt_part);
  const Trajectory synthetic = simulateDrift(gt_part, drift);
  EXPECT_TRUE(synthetic.front().T_ref_body.isApprox(SE3(), 0.0));
  const ErrorStats synthetic_stats = anchoredErrors(synthetic, gt_part);
  EXPECT_GT(synthetic_stats.end_point_m, 0.5);
  EXPECT_LT(synthetic_stats.end_point_m, 60.0);
}

}  // namespace
}  // namespace lcl::sim
