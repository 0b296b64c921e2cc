// `lcl synth` end to end, on the bundled demo case's ground truth (a TUM file).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../apps/run_cli.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl {
namespace {

using apps::testing::runLcl;

const std::string kDemoGt = std::string(LCL_BUNDLED_DATA_DIR) + "/cases/demo/gt.tum";

TEST(SynthCommand, WritesACaseWithIdentityFirstSlamPoseAndFitColumns) {
  io::testing::TempDir dir;
  const std::string out = dir.file("case");
  const auto run = runLcl(dir, {"synth", "--gt", kDemoGt, "--profile", "sgloc", "--seed", "5",
                                "--frames", "100:1100", "--out", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const io::Trajectory gt = io::readTrajectory(out + "/gt.tum");
  const io::Trajectory slam = io::readTrajectory(out + "/slam.tum");
  const std::vector<io::ScrObservation> scr = io::readScrPoses(out + "/scr.tum");
  ASSERT_EQ(gt.size(), 1000u);
  ASSERT_EQ(slam.size(), 1000u);
  ASSERT_EQ(scr.size(), 1000u);
  EXPECT_TRUE(slam.front().T_world_body.isApprox(SE3(), 1e-12));
  for (const io::ScrObservation& o : scr) ASSERT_TRUE(o.fit.has_value());
  const std::string yaml = io::testing::readText(out + "/case.yaml");
  EXPECT_NE(yaml.find("profile: sgloc, seed: 5"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("source: synthetic_drift"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("frames: {begin: 100, end: 1100"), std::string::npos) << yaml;
  EXPECT_NE(run.out.find("scr  (sgloc, seed 5): ATE"), std::string::npos) << run.out;
}

TEST(SynthCommand, SameSeedGivesTheSameFiles) {
  io::testing::TempDir dir;
  for (const char* name : {"a", "b"}) {
    const auto run = runLcl(dir, {"synth", "--gt", kDemoGt, "--profile", "lightloc-cross",
                                  "--frames", ":800", "--out", dir.file(name)});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  EXPECT_EQ(io::testing::readText(dir.file("a/scr.tum")),
            io::testing::readText(dir.file("b/scr.tum")));
  EXPECT_EQ(io::testing::readText(dir.file("a/slam.tum")),
            io::testing::readText(dir.file("b/slam.tum")));
}

TEST(SynthCommand, RejectsBadFramesAndProfileWithOneLine) {
  io::testing::TempDir dir;
  const auto bad_frames = runLcl(dir, {"synth", "--gt", kDemoGt, "--profile", "sgloc", "--frames",
                                       "50:10", "--out", dir.file("x")});
  EXPECT_NE(bad_frames.exit_code, 0);
  EXPECT_NE(bad_frames.err.find("--frames '50:10'"), std::string::npos) << bad_frames.err;
  const auto bad_profile =
      runLcl(dir, {"synth", "--gt", kDemoGt, "--profile", "posenet", "--out", dir.file("y")});
  EXPECT_NE(bad_profile.exit_code, 0);
  const auto short_odometry =
      runLcl(dir, {"synth", "--gt", kDemoGt, "--odometry", dir.file("a.tum"), "--profile", "sgloc",
                   "--out", dir.file("z")});
  EXPECT_NE(short_odometry.exit_code, 0);  // the file does not exist
  // A times file is for KITTI pose files (it was written into case.yaml, unread); a format
  // name is checked like --gt-format's.
  const auto times_on_tum = runLcl(dir, {"synth", "--gt", kDemoGt, "--times", dir.file("none.txt"),
                                         "--profile", "sgloc", "--out", dir.file("t")});
  EXPECT_EQ(times_on_tum.exit_code, 1);
  EXPECT_NE(times_on_tum.err.find("--times applies to KITTI pose files only"), std::string::npos)
      << times_on_tum.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("t")));
  const auto bad_format = runLcl(dir, {"synth", "--gt", kDemoGt, "--odometry-format", "foo",
                                       "--profile", "sgloc", "--out", dir.file("f")});
  EXPECT_EQ(bad_format.exit_code, 2) << bad_format.err;
}

}  // namespace
}  // namespace lcl
