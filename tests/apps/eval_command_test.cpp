// `lcl eval` end to end, through the real binary: the printed and JSON metrics are those of
// eval::computeMetrics on the same files, and bad input gives one error line.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "lcl/eval/metrics.hpp"
#include "lcl/io/extrinsics.hpp"
#include "lcl/io/trajectory.hpp"
#include "run_cli.hpp"

namespace lcl::apps {
namespace {

using io::testing::TempDir;
using testing::runLcl;

const std::string kDemo = std::string(LCL_BUNDLED_DATA_DIR) + "/cases/demo/";

std::string printed(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

TEST(EvalCommand, PrintsAndWritesTheMetricsOfTheLibrary) {
  const TempDir dir;
  const std::string json = dir.file("metrics.json");
  const testing::CliRun run = runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt",
                                           kDemo + "gt.tum", "--align", "se3", "--json", json});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2000 paired by time; alignment: se3"), std::string::npos) << run.out;

  const io::Trajectory estimate = io::readTrajectory(kDemo + "slam.tum");
  const io::Trajectory ground_truth = io::readTrajectory(kDemo + "gt.tum");
  eval::MetricsParams params;
  params.alignment = eval::Alignment::kSe3;
  const eval::Metrics expected = eval::computeMetrics(estimate, ground_truth, params);
  ASSERT_GT(expected.ate_m.mean, 0.1);  // SLAM drifts on the demo case
  EXPECT_NE(run.out.find(eval::formatMetrics(expected)), std::string::npos) << run.out;
  const std::string text = io::testing::readText(json);
  for (const double value : {expected.ate_m.mean, expected.ate_m.rmse, expected.are_deg.max,
                             expected.end_point_error_m}) {
    EXPECT_NE(text.find(printed(value)), std::string::npos) << printed(value) << " in\n" << text;
  }
  EXPECT_NE(text.find("\"alignment\": \"se3\""), std::string::npos) << text;
  const Vector3& t = expected.T_gt_est.translation();
  ASSERT_GT(t.norm(), 1e-3);  // the fit moves the drifting SLAM trajectory
  EXPECT_NE(text.find("\"translation_m\": [" + printed(t.x()) + ", " + printed(t.y()) + ", " +
                      printed(t.z()) + "]"),
            std::string::npos)
      << text;
}

// Ground truth on another clock that shares its first two stamps with the estimate: the
// metrics are over two chance pairs, and a note says so.
TEST(EvalCommand, AFewChancePairsGiveANoteOnTheTimeBase) {
  const TempDir dir;
  io::Trajectory shifted = io::readTrajectory(kDemo + "gt.tum");
  for (std::size_t k = 2; k < shifted.size(); ++k) shifted[k].t += 1000.5;
  const std::string gt = dir.file("gt.tum");
  io::writeTrajectory(gt, shifted, io::TrajectoryFormat::kTum);
  const testing::CliRun run = runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", gt});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2 paired by time"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("lcl eval: " + gt +
                         ": only 2 of its 2000 poses lie in the time span it "
                         "shares with " +
                         kDemo + "slam.tum"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("are they stamped on the same time base? (--max-dt widens"),
            std::string::npos)
      << run.err;
  // 7 of every 10 stamps 0.03 s off: 600 pairs, of the 1999 estimated poses within the shared
  // span (the first is 0.03 s before it).
  io::Trajectory jittered = io::readTrajectory(kDemo + "gt.tum");
  for (std::size_t k = 0; k < jittered.size(); ++k) jittered[k].t += k % 10 < 7 ? 0.03 : 0.0;
  const std::string jittered_gt = dir.file("jittered.tum");
  io::writeTrajectory(jittered_gt, jittered, io::TrajectoryFormat::kTum);
  const testing::CliRun few =
      runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", jittered_gt});
  ASSERT_EQ(few.exit_code, 0) << few.err;
  EXPECT_NE(few.err.find("lcl eval: " + jittered_gt + ": only 600 poses pair with " + kDemo +
                         "slam.tum in the time span both cover"),
            std::string::npos)
      << few.err;
  EXPECT_NE(few.err.find("where the sparser of the two has 1999"), std::string::npos) << few.err;
  // The same clock: the whole ground truth; its first 300 poses only, at ten times the rate
  // (every pose of the estimate in that span pairs); its last 300.
  const io::Trajectory whole = io::readTrajectory(kDemo + "gt.tum");
  io::Trajectory first_fast, last;
  for (std::size_t k = 0; k < 300; ++k) {
    for (int copy = 0; copy < 10; ++copy) {
      first_fast.push_back({whole[k].t + 0.001 * copy, whole[k].T_world_body});
    }
  }
  last.assign(whole.end() - 300, whole.end());
  const std::string fast = dir.file("first_fast.tum");
  const std::string tail = dir.file("last.tum");
  io::writeTrajectory(fast, first_fast, io::TrajectoryFormat::kTum);
  io::writeTrajectory(tail, last, io::TrajectoryFormat::kTum);
  for (const std::string& ground_truth : {kDemo + "gt.tum", fast, tail}) {
    const testing::CliRun same_clock =
        runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", ground_truth});
    ASSERT_EQ(same_clock.exit_code, 0) << same_clock.err;
    EXPECT_EQ(same_clock.err.find("time base"), std::string::npos)
        << ground_truth << ": " << same_clock.err;
  }
}

// The demo's ground truth as poses of PIN-SLAM's NCLT body: the extrinsic brings them back.
TEST(EvalCommand, ABodyExtrinsicMovesTheEstimateIntoTheGroundTruthBody) {
  const TempDir dir;
  io::Trajectory other_body = io::readTrajectory(kDemo + "gt.tum");
  const SE3 T_ncltBody_pinBody = io::ncltBodyFromPinSlamBody();
  for (io::StampedPose& pose : other_body)
    pose.T_world_body = pose.T_world_body * T_ncltBody_pinBody;
  const std::string est = dir.file("pin_body.tum");
  io::writeTrajectory(est, other_body, io::TrajectoryFormat::kTum);
  const testing::CliRun moved = runLcl(
      dir, {"eval", "--est", est, "--gt", kDemo + "gt.tum", "--body-extrinsic", "nclt-pin-slam"});
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  EXPECT_NE(moved.out.find("ATE (m):   mean 0.000  median 0.000  rmse 0.000  max 0.000"),
            std::string::npos)
      << moved.out;
  const testing::CliRun unmoved = runLcl(dir, {"eval", "--est", est, "--gt", kDemo + "gt.tum"});
  ASSERT_EQ(unmoved.exit_code, 0) << unmoved.err;
  EXPECT_EQ(unmoved.out.find("ATE (m):   mean 0.000  median 0.000  rmse 0.000  max 0.000"),
            std::string::npos)
      << unmoved.out;
  // An extrinsic that is not its own inverse (45 deg of yaw and an offset): T_bodyEst_bodyGt.
  const std::string text = "0.3 -0.2 0.5 0 0 0.38268343236508978 0.92387953251128674";
  const SE3 T_bodyEst_bodyGt = io::parseBodyExtrinsic(text);
  io::Trajectory est_body = io::readTrajectory(kDemo + "gt.tum");
  for (io::StampedPose& pose : est_body) {
    pose.T_world_body = pose.T_world_body * T_bodyEst_bodyGt.inverse();
  }
  const std::string est2 = dir.file("est_body.tum");
  io::writeTrajectory(est2, est_body, io::TrajectoryFormat::kTum);
  const testing::CliRun custom =
      runLcl(dir, {"eval", "--est", est2, "--gt", kDemo + "gt.tum", "--body-extrinsic", text});
  ASSERT_EQ(custom.exit_code, 0) << custom.err;
  EXPECT_NE(custom.out.find("ATE (m):   mean 0.000  median 0.000  rmse 0.000  max 0.000"),
            std::string::npos)
      << custom.out;
}

TEST(EvalCommand, BadInputGivesOneLineAndNoJson) {
  const TempDir dir;
  const std::string bad = dir.write("bad.tum", "0 0 0 0 0 0 0 1\n0.1 nan 0 0 0 0 0 1\n");
  const std::string json = dir.file("metrics.json");
  const testing::CliRun run =
      runLcl(dir, {"eval", "--est", bad, "--gt", kDemo + "gt.tum", "--json", json});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(run.err.rfind("lcl: error: " + bad + ":2: ", 0), 0u) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(json));

  const testing::CliRun usage =
      runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", kDemo + "gt.tum", "--align", "x"});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_EQ(usage.err.rfind("lcl: error: ", 0), 0u) << usage.err;
  EXPECT_EQ(usage.err.find('\n'), usage.err.size() - 1) << usage.err;
  EXPECT_NE(usage.err.find("--align"), std::string::npos) << usage.err;

  const std::string shifted =
      dir.write("shifted.tum", "1000 0 0 0 0 0 0 1\n1000.1 1 0 0 0 0 0 1\n");
  const testing::CliRun apart =
      runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", shifted, "--json", json});
  EXPECT_NE(apart.exit_code, 0);
  EXPECT_EQ(apart.err.rfind("lcl: error: " + shifted + ": no pose within 0.02 s of a pose of " +
                                kDemo + "slam.tum",
                            0),
            0u)
      << apart.err;
  EXPECT_EQ(apart.err.find('\n'), apart.err.size() - 1) << apart.err;
  EXPECT_FALSE(std::filesystem::exists(json));
}

}  // namespace
}  // namespace lcl::apps
