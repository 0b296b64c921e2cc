// The real trajectory files of ../shared/data read as they are (skipped when missing).
#include <gtest/gtest.h>

#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"
#include "shared_data.hpp"
#include "trajectory_test_util.hpp"

namespace lcl::io {
namespace {

std::string sharedFile(const std::string& relative) {
  return std::string(LCL_SHARED_DATA_DIR) + "/" + relative;
}

TEST(RealTrajectories, KittiCaseTumFiles) {
  for (const char* name : {"gt.tum", "slam.tum", "scr.tum"}) {
    const std::string path = sharedFile(std::string("cases/kitti00_sgloc/") + name);
    LCL_SKIP_UNLESS_SHARED_FILE(path);
    EXPECT_EQ(detectTrajectoryFormat(path), TrajectoryFormat::kTum) << name;
    const Trajectory trajectory = readTrajectory(path);
    EXPECT_EQ(trajectory.size(), 4541u) << name;
    EXPECT_NEAR(trajectory[1].t, 0.103736, 1e-12) << name;
  }
  const std::string scr = sharedFile("cases/kitti00_sgloc/scr.tum");
  const std::vector<ScrObservation> obs = readScrPoses(scr);
  ASSERT_EQ(obs.size(), 4541u);
  ASSERT_TRUE(obs[0].fit.has_value());
  EXPECT_EQ(obs[0].fit->num_points, 2369u);
}

TEST(RealTrajectories, KittiGroundTruthWithTimesMatchesTheTumCopy) {
  const std::string kitti = sharedFile("kitti/gt/00.txt");
  const std::string times = sharedFile("kitti/times/00.txt");
  const std::string tum = sharedFile("cases/kitti00_sgloc/gt.tum");
  LCL_SKIP_UNLESS_SHARED_FILE(kitti);
  LCL_SKIP_UNLESS_SHARED_FILE(times);
  LCL_SKIP_UNLESS_SHARED_FILE(tum);
  TrajectoryReadOptions options;
  options.kitti_times_path = times;
  const Trajectory from_kitti = readTrajectory(kitti, options);
  const Trajectory from_tum = readTrajectory(tum);
  ASSERT_EQ(from_kitti.size(), from_tum.size());
  for (std::size_t k = 0; k < from_kitti.size(); k += 500) {
    EXPECT_NEAR(from_kitti[k].t, from_tum[k].t, 1e-6);
    EXPECT_LT(
        (from_kitti[k].T_world_body.translation() - from_tum[k].T_world_body.translation()).norm(),
        1e-5);
  }
}

TEST(RealTrajectories, NcltGroundTruthCsv) {
  const std::string path = sharedFile("nclt/groundtruth_2012-01-22_at_velodyne_5hz.csv");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const Trajectory trajectory = readTrajectory(path);
  ASSERT_EQ(trajectory.size(), 25998u);
  EXPECT_NEAR(trajectory[0].t, 1327250114.805761, 1e-6);
  EXPECT_NEAR(trajectory[0].T_world_body.translation().x(), 75.452791, 1e-12);
  // About 5 Hz, an hour and a half long.
  const double duration = trajectory.back().t - trajectory.front().t;
  EXPECT_NEAR(duration / static_cast<double>(trajectory.size() - 1), 0.2, 0.05);
}

TEST(RealTrajectories, MulranKittiLayoutWithoutTimes) {
  const std::string path = sharedFile("mulran/DCC_01_gt.txt");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const Trajectory trajectory = readTrajectory(path);
  ASSERT_EQ(trajectory.size(), 5542u);
  EXPECT_DOUBLE_EQ(trajectory[10].t, 1.0);
}

}  // namespace
}  // namespace lcl::io
