// SCR pose files (TUM + fit statistics) and SGLoc/LightLoc prediction files.
#include <gtest/gtest.h>

#include <random>

#include "lcl/core/alignment.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/io/nclt.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/sgloc.hpp"
#include "trajectory_test_util.hpp"

namespace lcl::io {
namespace {

using testing_util::samplePose;
using testing_util::tempPath;
using testing_util::writeTempFile;

std::string scrErrorOf(const std::string& path) {
  try {
    readScrPoses(path);
  } catch (const ParseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParseError for " << path;
  return "";
}

TEST(ScrPoses, ReadsWithAndWithoutFitStatistics) {
  const std::string path =
      writeTempFile("scr.txt", "0.0 1 2 3 0 0 0 1 0.473889 0.382781 2369\n0.1 1 2 3 0 0 0 1\n");
  const std::vector<ScrObservation> obs = readScrPoses(path);
  ASSERT_EQ(obs.size(), 2u);
  ASSERT_TRUE(obs[0].fit.has_value());
  EXPECT_DOUBLE_EQ(obs[0].fit->inlier_ratio, 0.473889);
  EXPECT_DOUBLE_EQ(obs[0].fit->inlier_rmse, 0.382781);
  EXPECT_EQ(obs[0].fit->num_points, 2369u);
  EXPECT_FALSE(obs[1].fit.has_value());
  EXPECT_EQ(obs[1].T_world_body.translation(), Vector3(1, 2, 3));
}

// Stamped in integer nanoseconds like a HeLiPR or ROS trajectory: read in seconds, as
// readTrajectory reads the SLAM file stamped the same way.
TEST(ScrPoses, IntegerNanosecondTimesAreReadAsSeconds) {
  const std::string path = writeTempFile("scr_ns.txt",
                                         "1600000000000000000 1 2 3 0 0 0 1 0.5 0.4 2000\n"
                                         "1600000000100000000 1 2 3 0 0 0 1\n");
  const std::vector<ScrObservation> obs = readScrPoses(path);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_DOUBLE_EQ(obs[0].t, 1600000000.0);
  EXPECT_DOUBLE_EQ(obs[1].t, 1600000000.1);
  const std::vector<double> slam_times =
      timesOf(readTrajectory(writeTempFile("slam_ns.txt", "1600000000100000000 0 0 0 0 0 0 1\n")));
  EXPECT_DOUBLE_EQ(slam_times[0], obs[1].t);
  const std::string mixed = writeTempFile(
      "scr_ns_mixed.txt", "1600000000000000000 1 2 3 0 0 0 1\n1600000000.1 1 2 3 0 0 0 1\n");
  try {
    readScrPoses(mixed);
    FAIL() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_NE(
        std::string(e.what()).find(mixed + ":2: time '1600000000.1' is not integer nanoseconds"),
        std::string::npos)
        << e.what();
  }
}

TEST(ScrPoses, RoundTripIsExact) {
  std::vector<ScrObservation> written;
  for (int k = 0; k < 10; ++k) {
    ScrObservation obs{0.1 * k, samplePose(k), std::nullopt};
    if (k % 3 != 0)
      obs.fit = ScrFitStats{0.1 * k, 0.01 * k + 1e-16, static_cast<std::size_t>(100 * k)};
    written.push_back(obs);
  }
  const std::string path = tempPath("scr_roundtrip.txt");
  writeScrPoses(path, written);
  const std::vector<ScrObservation> read = readScrPoses(path);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k].t, written[k].t);
    EXPECT_TRUE(read[k].T_world_body.isApprox(written[k].T_world_body, 1e-15));
    ASSERT_EQ(read[k].fit.has_value(), written[k].fit.has_value());
    if (read[k].fit) {
      EXPECT_EQ(read[k].fit->inlier_ratio, written[k].fit->inlier_ratio);
      EXPECT_EQ(read[k].fit->inlier_rmse, written[k].fit->inlier_rmse);
      EXPECT_EQ(read[k].fit->num_points, written[k].fit->num_points);
    }
  }
  EXPECT_EQ(toTrajectory(read).size(), read.size());
}

TEST(ScrPoses, RejectsBadStatisticsAndColumns) {
  EXPECT_NE(scrErrorOf(writeTempFile("r.scr", "0 0 0 0 0 0 0 1 1.5 0.1 10\n"))
                .find("r.scr:1: inlier_ratio"),
            std::string::npos);
  EXPECT_NE(scrErrorOf(writeTempFile("e.scr", "0 0 0 0 0 0 0 1 0.5 -0.1 10\n")).find("inlier_rmse"),
            std::string::npos);
  EXPECT_NE(scrErrorOf(writeTempFile("n.scr", "0 0 0 0 0 0 0 1 0.5 0.1 10.5\n")).find("num_points"),
            std::string::npos);
  EXPECT_NE(
      scrErrorOf(writeTempFile("c.scr", "0 0 0 0 0 0 0 1 0.5 0.1\n")).find("c.scr:1: expected"),
      std::string::npos);
  EXPECT_NE(
      scrErrorOf(writeTempFile("b.scr", "1 0 0 0 0 0 0 1\n0 0 0 0 0 0 0 1\n")).find("backwards"),
      std::string::npos);
  EXPECT_NE(scrErrorOf(writeTempFile("q.scr", "0 0 0 0 0 0 0 0.5\n")).find("quaternion"),
            std::string::npos);
  EXPECT_THROW(readScrPoses(writeTempFile("z.scr", "")), ParseError);
  // num_points goes into an int downstream: above 2^31 - 1 it is an error, not a wrap-around.
  EXPECT_NE(scrErrorOf(writeTempFile("p.scr", "0 0 0 0 0 0 0 1 0.5 0.1 3000000000\n"))
                .find("p.scr:1: num_points 3000000000"),
            std::string::npos);
  EXPECT_NE(scrErrorOf(writeTempFile("f.scr", "0 0 0 1e300 0 0 0 1\n")).find("f.scr:1: position"),
            std::string::npos);
}

struct SglocFixture {
  SglocFiles files;
  std::vector<SE3> T_world_body;
};

// Two frames written the way SGLoc's test script writes them.
SglocFixture writeSglocFiles(const std::string& tag) {
  SglocFixture fx;
  const Vector3 mean(-104.2464047, -381.2804443, 8.2290920);  // SGLoc's NCLT_pose_stats.txt
  std::string pred_t, pred_q;
  for (int k = 0; k < 2; ++k) {
    const SE3 T = samplePose(k + 1);
    fx.T_world_body.push_back(T);
    const Vector3 t = T.translation() - mean;
    const Eigen::Quaterniond& q = T.quaternion();
    char line[256];
    std::snprintf(line, sizeof(line), "%.17g %.17g %.17g\n", t.x(), t.y(), t.z());
    pred_t += line;
    std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g\n", q.w(), q.x(), q.y(), q.z());
    pred_q += line;
  }
  fx.files.pred_t_path = writeTempFile(tag + "_pred_t.txt", pred_t);
  fx.files.pred_q_path = writeTempFile(tag + "_pred_q.txt", pred_q);
  fx.files.pose_stats_path = writeTempFile(
      tag + "_stats.txt", "-104.2464047 -381.2804443 8.2290920\n118.87 193.54 4.88\n");
  fx.files.frame_times = {1326030975.726043, 1326030975.926043};
  return fx;
}

TEST(SglocPredictions, AddsMeanReadsScalarFirstQuaternionAndTimes) {
  const SglocFixture fx = writeSglocFiles("ok");
  const std::vector<ScrObservation> obs = readSglocPredictions(fx.files);
  ASSERT_EQ(obs.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(obs[k].t, fx.files.frame_times[k]);
    EXPECT_TRUE(obs[k].T_world_body.isApprox(fx.T_world_body[k], 1e-9)) << obs[k].T_world_body;
    EXPECT_FALSE(obs[k].fit.has_value());
  }
}

TEST(SglocPredictions, AppliesTheBodyExtrinsic) {
  SglocFixture fx = writeSglocFiles("extr");
  fx.files.T_body_scrBody = SE3(SO3::Exp(Vector3(0, 0, 0.3)), Vector3(0.5, 0, 1));
  const std::vector<ScrObservation> obs = readSglocPredictions(fx.files);
  // The files hold T_world_scrBody; the reader returns T_world_body = T_world_scrBody
  // T_scrBody_body.
  EXPECT_TRUE((obs[0].T_world_body * fx.files.T_body_scrBody).isApprox(fx.T_world_body[0], 1e-9));
}

std::string sglocErrorOf(const SglocFiles& files) {
  try {
    readSglocPredictions(files);
  } catch (const ParseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParseError";
  return "";
}

// Each malformed file is named with its line and the problem.
TEST(SglocPredictions, ABadRowNamesItsFileLineAndProblem) {
  SglocFixture fx = writeSglocFiles("bad_t");
  fx.files.pred_t_path = writeTempFile("bad_t_pred_t.txt", "1 2 3\n1 2\n");
  std::string message = sglocErrorOf(fx.files);
  EXPECT_NE(message.find(fx.files.pred_t_path + ":2: expected 'x y z', got 2 columns"),
            std::string::npos)
      << message;

  fx = writeSglocFiles("nan_q");
  fx.files.pred_q_path = writeTempFile("nan_q_pred_q.txt", "1 0 0 0\nnan 0 0 0\n");
  message = sglocErrorOf(fx.files);
  EXPECT_NE(message.find(fx.files.pred_q_path + ":2:"), std::string::npos) << message;

  fx = writeSglocFiles("norm_q");
  fx.files.pred_q_path = writeTempFile("norm_q_pred_q.txt", "1 0 0 0\n0.5 0 0 0\n");
  message = sglocErrorOf(fx.files);
  EXPECT_NE(message.find(fx.files.pred_q_path + ":2:"), std::string::npos) << message;
  EXPECT_NE(message.find("quaternion"), std::string::npos) << message;

  fx = writeSglocFiles("bad_stats");
  fx.files.pose_stats_path = writeTempFile("bad_stats.txt", "-104.2 abc 8.2\n");
  message = sglocErrorOf(fx.files);
  EXPECT_NE(message.find(fx.files.pose_stats_path + ":1:"), std::string::npos) << message;
  EXPECT_NE(message.find("abc"), std::string::npos) << message;

  fx = writeSglocFiles("count_t");
  fx.files.frame_times.push_back(1326030976.5);
  message = sglocErrorOf(fx.files);
  EXPECT_NE(message.find(fx.files.pred_t_path), std::string::npos) << message;
  EXPECT_NE(message.find("2 rows, expected 3"), std::string::npos) << message;
}

TEST(SglocPredictions, RejectsMismatchedRowCounts) {
  SglocFixture fx = writeSglocFiles("count");
  fx.files.frame_times.push_back(1326030976.0);
  EXPECT_THROW(readSglocPredictions(fx.files), ParseError);
  fx = writeSglocFiles("count_q");
  fx.files.pred_q_path = writeTempFile("count_q_short.txt", "1 0 0 0\n");
  EXPECT_THROW(readSglocPredictions(fx.files), ParseError);
  fx = writeSglocFiles("cols");
  fx.files.pred_q_path = writeTempFile("cols_q.txt", "1 0 0\n1 0 0 0\n");
  EXPECT_THROW(readSglocPredictions(fx.files), ParseError);
  fx = writeSglocFiles("times");
  fx.files.frame_times = {2.0, 1.0};
  EXPECT_THROW(readSglocPredictions(fx.files), ParseError);
}

// SGLoc's frames, simulated from its data loader: scan points are p_scan = S p_body with
// S = diag(1, 1, -1), the network learns scene coordinates R_gt p_scan + t_gt, and RANSAC/Kabsch
// fits (R, t) from p_scan to them. The fit is the ground-truth T_world_body itself, so the pose
// extrinsic is the identity; S (det -1) concerns the points only.
TEST(SglocPredictions, ScanReflectionLeavesThePoseExtrinsicIdentity) {
  const SE3 T_world_body(ncltRotation(0.05, -0.02, 1.2), Vector3(-120.0, -350.0, 4.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-30.0, 30.0);
  std::vector<Vector3> p_scan, scene;
  for (int k = 0; k < 50; ++k) {
    const Vector3 p_body(coord(rng), coord(rng), 0.1 * coord(rng));
    p_scan.push_back(sglocScanPoint(p_body));
    EXPECT_EQ(p_scan.back(), Vector3(p_body.x(), p_body.y(), -p_body.z()));
    scene.push_back(T_world_body.rotation() * p_scan.back() + T_world_body.translation());
  }
  const SE3 fitted = alignRigid(scene, p_scan);
  EXPECT_TRUE(fitted.isApprox(T_world_body, 1e-9)) << fitted;
  EXPECT_TRUE(SglocFiles{}.T_body_scrBody.isApprox(SE3(), 0.0));
}

}  // namespace
}  // namespace lcl::io
