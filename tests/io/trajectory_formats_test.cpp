// Readers and writers of TUM, KITTI, NCLT and HeLiPR trajectories: round trips, format
// detection and every rejected input.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/nclt.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"
#include "trajectory_test_util.hpp"

namespace lcl::io {
namespace {

using testing_util::samplePose;
using testing_util::tempPath;
using testing_util::writeTempFile;

Trajectory sampleTrajectory(int n, double t0 = 1.5) {
  Trajectory trajectory;
  for (int k = 0; k < n; ++k) trajectory.push_back({t0 + 0.1 * k + 1e-13 * k, samplePose(k)});
  return trajectory;
}

void expectSameTrajectory(const Trajectory& a, const Trajectory& b, double time_tol,
                          double pose_tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].t, b[k].t, time_tol) << "pose " << k;
    EXPECT_TRUE(a[k].T_world_body.isApprox(b[k].T_world_body, pose_tol))
        << "pose " << k << ": " << a[k].T_world_body << " vs " << b[k].T_world_body;
  }
}

// The message of the ParseError that reading `path` raises.
std::string parseErrorOf(const std::string& path, const TrajectoryReadOptions& options = {}) {
  try {
    readTrajectory(path, options);
  } catch (const ParseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParseError for " << path;
  return "";
}

TEST(TrajectoryFormats, TumRoundTripIsExact) {
  const Trajectory written = sampleTrajectory(20);
  const std::string path = tempPath("roundtrip.tum");
  writeTrajectory(path, written, TrajectoryFormat::kTum);
  const Trajectory read = readTrajectory(path);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k].t, written[k].t)
        << "the shortest exact text must round-trip a double exactly";
    EXPECT_EQ(read[k].T_world_body.translation(), written[k].T_world_body.translation());
  }
  expectSameTrajectory(read, written, 0.0, 1e-15);
}

TEST(TrajectoryFormats, KittiRoundTripWithTimesFile) {
  const Trajectory written = sampleTrajectory(15);
  const std::string path = tempPath("roundtrip.kitti");
  const std::string times = tempPath("roundtrip_times.txt");
  writeTrajectory(path, written, TrajectoryFormat::kKitti);
  writeTimes(times, written);
  TrajectoryReadOptions options;
  options.kitti_times_path = times;
  EXPECT_EQ(detectTrajectoryFormat(path), TrajectoryFormat::kKitti);
  expectSameTrajectory(readTrajectory(path, options), written, 0.0, 1e-14);
}

TEST(TrajectoryFormats, KittiWithoutTimesUsesFramePeriod) {
  const std::string path = tempPath("no_times.kitti");
  writeTrajectory(path, sampleTrajectory(4), TrajectoryFormat::kKitti);
  TrajectoryReadOptions options;
  options.kitti_frame_period_s = 0.25;
  const Trajectory read = readTrajectory(path, options);
  ASSERT_EQ(read.size(), 4u);
  EXPECT_DOUBLE_EQ(read[3].t, 0.75);
}

TEST(TrajectoryFormats, NcltRotationIsRzRyRx) {
  const double roll = 0.1, pitch = -0.2, yaw = 2.5;
  const Matrix3 expected =
      (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
       Eigen::AngleAxisd(roll, Vector3::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(ncltRotation(roll, pitch, yaw).matrix().isApprox(expected, 1e-14));
  // A yaw of +90 deg turns the body x axis onto world y.
  EXPECT_TRUE((ncltRotation(0, 0, M_PI / 2) * Vector3::UnitX()).isApprox(Vector3::UnitY(), 1e-14));
  EXPECT_TRUE(
      ncltRollPitchYaw(ncltRotation(roll, pitch, yaw)).isApprox(Vector3(roll, pitch, yaw), 1e-12));
}

TEST(TrajectoryFormats, NcltReadsMicrosecondsAndRoundTrips) {
  const std::string path =
      writeTempFile("a.csv",
                    "1327250114805761,75.452791,108.025692,-3.298801,-0.0168,0.0115,-0.3037\n"
                    "1327250115005766,75.5,108.0,-3.3,-0.0167,0.0103,-0.3036\n");
  EXPECT_EQ(detectTrajectoryFormat(path), TrajectoryFormat::kNclt);
  const Trajectory read = readTrajectory(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_NEAR(read[0].t, 1327250114.805761, 1e-6);
  EXPECT_TRUE(
      read[0].T_world_body.rotation().isApprox(ncltRotation(-0.0168, 0.0115, -0.3037), 1e-14));
  EXPECT_EQ(read[0].T_world_body.translation(), Vector3(75.452791, 108.025692, -3.298801));

  const std::string copy = tempPath("copy.csv");
  writeTrajectory(copy, read, TrajectoryFormat::kNclt);
  expectSameTrajectory(readTrajectory(copy), read, 1e-6, 1e-12);
}

TEST(TrajectoryFormats, HeliprNanosecondsDetectedAndRoundTrip) {
  const std::string path =
      writeTempFile("helipr.txt",
                    "1692673500123456789 1.0 2.0 3.0 0 0 0 1\n"
                    "1692673500223456789 1.5 2.0 3.0 0 0 0.0499792 0.9987503\n");
  EXPECT_EQ(detectTrajectoryFormat(path), TrajectoryFormat::kHelipr);
  const Trajectory read = readTrajectory(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_NEAR(read[0].t, 1692673500.123456789, 1e-6);
  EXPECT_NEAR(read[1].t - read[0].t, 0.1, 1e-6);
  const std::string copy = tempPath("helipr_copy.txt");
  writeTrajectory(copy, read, TrajectoryFormat::kHelipr);
  expectSameTrajectory(readTrajectory(copy), read, 1e-6, 1e-12);
  // Overridable: the same file read as TUM keeps the raw number as seconds.
  TrajectoryReadOptions as_tum;
  as_tum.format = TrajectoryFormat::kTum;
  EXPECT_NEAR(readTrajectory(path, as_tum)[0].t, 1.692673500123456789e18, 1e3);
  // A first stamp beyond 64 bits is still one, named at its own line (it was read as TUM
  // seconds, and the next line "went backwards").
  const std::string message = parseErrorOf(
      writeTempFile("helipr_overflow.txt",
                    "99999999999999999999 1 2 3 0 0 0 1\n1692673500123456789 1 2 3 0 0 0 1\n"));
  EXPECT_NE(message.find("helipr_overflow.txt:1: time '99999999999999999999' is not integer "
                         "nanoseconds within 64 bits"),
            std::string::npos)
      << message;
}

TEST(TrajectoryFormats, DetectsTumAndScrColumns) {
  EXPECT_EQ(detectTrajectoryFormat(writeTempFile("d.tum", "# t x y z\n0.5 1 2 3 0 0 0 1\n")),
            TrajectoryFormat::kTum);
  EXPECT_EQ(detectTrajectoryFormat(writeTempFile("d.scr", "0.5 1 2 3 0 0 0 1 0.5 0.3 100\n")),
            TrajectoryFormat::kTum);
  EXPECT_THROW(detectTrajectoryFormat(writeTempFile("d.bad", "1 2 3 4 5\n")), ParseError);
}

TEST(TrajectoryFormats, FormatNamesRoundTrip) {
  for (const auto f : {TrajectoryFormat::kAuto, TrajectoryFormat::kTum, TrajectoryFormat::kKitti,
                       TrajectoryFormat::kNclt, TrajectoryFormat::kHelipr}) {
    EXPECT_EQ(parseTrajectoryFormat(toString(f)), f);
  }
  EXPECT_THROW(parseTrajectoryFormat("euroc"), InvalidArgument);
}

TEST(TrajectoryFormats, FourDecimalQuaternionIsNormalized) {
  // PIN-SLAM keeps 4 decimals: this quaternion has norm 1.00004.
  const std::string path =
      writeTempFile("pin.tum", "0.0 1.0 2.0 3.0 0.0123 -0.4567 0.0089 0.8895\n");
  const Trajectory read = readTrajectory(path);
  EXPECT_NEAR(read[0].T_world_body.quaternion().norm(), 1.0, 1e-15);
  EXPECT_NEAR(read[0].T_world_body.quaternion().y(),
              -0.4567 / Eigen::Vector4d(0.0123, -0.4567, 0.0089, 0.8895).norm(), 1e-15);
}

TEST(TrajectoryFormats, RejectsQuaternionFarFromUnit) {
  const std::string message =
      parseErrorOf(writeTempFile("q.tum", "0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 0.1 1.05\n"));
  EXPECT_NE(message.find("q.tum:2: quaternion norm"), std::string::npos) << message;
}

TEST(TrajectoryFormats, RejectsWrongColumnCount) {
  const std::string message =
      parseErrorOf(writeTempFile("cols.tum", "0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 1\n"));
  EXPECT_NE(message.find("cols.tum:2: expected 8 columns"), std::string::npos) << message;
  TrajectoryReadOptions nclt;
  nclt.format = TrajectoryFormat::kNclt;
  EXPECT_NE(parseErrorOf(writeTempFile("cols.csv", "1,2,3,4,5,6\n"), nclt).find("cols.csv:1"),
            std::string::npos);
}

TEST(TrajectoryFormats, RejectsNanInfAndText) {
  EXPECT_NE(parseErrorOf(writeTempFile("nan.tum", "0 nan 0 0 0 0 0 1\n"))
                .find("nan.tum:1: column 2 'nan' is not finite"),
            std::string::npos);
  EXPECT_NE(parseErrorOf(writeTempFile("inf.tum", "0 0 0 0 0 0 0 1\n1 0 inf 0 0 0 0 1\n"))
                .find("inf.tum:2:"),
            std::string::npos);
  EXPECT_NE(
      parseErrorOf(writeTempFile("txt.tum", "0 0 0 0 0 0 0 1x\n")).find("'1x' is not a number"),
      std::string::npos);
  // Beyond a double's range (and a long double's): not finite; below it: 0.
  for (const char* huge : {"1e400", "-1e400", "1e5000"}) {
    const std::string message =
        parseErrorOf(writeTempFile("huge.tum", std::string("0 ") + huge + " 0 0 0 0 0 1\n"));
    EXPECT_NE(message.find(std::string("column 2 '") + huge + "' is not finite"), std::string::npos)
        << message;
  }
  const Trajectory tiny = readTrajectory(writeTempFile("tiny.tum", "0 1e-400 0 0 0 0 0 1\n"));
  EXPECT_EQ(tiny.front().T_world_body.translation().x(), 0.0);
  // strtod would read these as 16 and 8.
  EXPECT_NE(parseErrorOf(writeTempFile("hex.tum", "0x10 0 0 0 0 0 0 1\n"))
                .find("hex.tum:1: column 1 '0x10' is not a number"),
            std::string::npos);
  EXPECT_NE(parseErrorOf(writeTempFile("hexfloat.tum", "0 0x1p3 0 0 0 0 0 1\n"))
                .find("column 2 '0x1p3' is not a number"),
            std::string::npos);
}

TEST(TrajectoryFormats, RejectsTimestampsGoingBackwards) {
  const std::string message = parseErrorOf(
      writeTempFile("back.tum", "1.0 0 0 0 0 0 0 1\n# comment\n\n0.5 0 0 0 0 0 0 1\n"));
  EXPECT_NE(message.find("back.tum:4: timestamp 0.5 goes backwards"), std::string::npos) << message;
  // Equal stamps are not backwards.
  EXPECT_EQ(readTrajectory(writeTempFile("eq.tum", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n")).size(),
            2u);
}

// KITTI rows that lost their last number look like TUM with the SCR fit columns; an error that
// follows from the guess says it was one. With the format given there is no guess to name.
TEST(TrajectoryFormats, AnErrorAfterGuessingTumFrom11NumbersNamesTheGuess) {
  const std::string kitti_11 = writeTempFile(
      "eleven.txt",
      "1 0 0 0 0 1 0 0 0 0 1\n0.9999978 0.0005 -0.002 -0.047 -0.0005 0.9999992 -0.001 "
      "-0.028 0.002 0.001 0.9999971\n");
  const std::string guessed = parseErrorOf(kitti_11);
  EXPECT_NE(guessed.find("eleven.txt:2: read as TUM with SCR fit columns, from the 11 numbers of "
                         "line 1 (a KITTI row has 12: give the format explicitly if it is KITTI): "
                         "timestamp 0.9999978 goes backwards (previous 1)"),
            std::string::npos)
      << guessed;
  TrajectoryReadOptions tum;
  tum.format = TrajectoryFormat::kTum;
  const std::string given = parseErrorOf(kitti_11, tum);
  EXPECT_NE(given.find("goes backwards"), std::string::npos) << given;
  EXPECT_EQ(given.find("read as TUM"), std::string::npos) << given;
}

TEST(TrajectoryFormats, RejectsEmptyAndCommentOnlyFiles) {
  EXPECT_NE(parseErrorOf(writeTempFile("empty.tum", "")).find("empty.tum:0: no data line"),
            std::string::npos);
  EXPECT_THROW(readTrajectory(writeTempFile("comments.tum", "# only\n\n")), ParseError);
}

TEST(TrajectoryFormats, MissingFileIsAnErrorNamingIt) {
  try {
    readTrajectory(tempPath("does_not_exist.tum"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.tum"), std::string::npos);
  }
}

TEST(TrajectoryFormats, RejectsKittiTimesOfWrongCountAndNonRotation) {
  const std::string path = tempPath("count.kitti");
  writeTrajectory(path, sampleTrajectory(3), TrajectoryFormat::kKitti);
  TrajectoryReadOptions options;
  // Each times-file problem names the times file, its line, and what is wrong.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0\n0.1\n", "count_times.txt:2: 2 times for 3 poses in "},
      {"0\nabc\n0.2\n", "count_times.txt:2: column 1 'abc' is not a number"},
      {"0\n0.2\n0.1\n", "count_times.txt:3: timestamp 0.1 goes backwards (previous 0.2)"},
      {"0\n0.1 7\n0.2\n", "count_times.txt:2: expected 1 time (s), got 2 columns"}};
  for (const auto& [times, expected] : cases) {
    options.kitti_times_path = writeTempFile("count_times.txt", times);
    const std::string message = parseErrorOf(path, options);
    EXPECT_NE(message.find(expected), std::string::npos) << times << " -> " << message;
  }
  const std::string scaled = parseErrorOf(
      writeTempFile("scaled.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 2 0 0 0 0 2 0\n"));
  EXPECT_NE(scaled.find("scaled.kitti:2:"), std::string::npos) << scaled;
  EXPECT_NE(scaled.find("not a rotation"), std::string::npos) << scaled;
  const std::string short_row = parseErrorOf(
      writeTempFile("short.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n"), [] {
        TrajectoryReadOptions kitti;
        kitti.format = TrajectoryFormat::kKitti;
        return kitti;
      }());
  EXPECT_NE(short_row.find("short.kitti:2: expected 12 numbers"), std::string::npos) << short_row;
  const std::string helipr = parseErrorOf(writeTempFile("fraction.helipr",
                                                        "1317357625557632000 0 0 0 0 0 0 1\n"
                                                        "1317357625657632000.5 0 0 0 0 0 0 1\n"),
                                          [] {
                                            TrajectoryReadOptions options_helipr;
                                            options_helipr.format = TrajectoryFormat::kHelipr;
                                            return options_helipr;
                                          }());
  EXPECT_NE(helipr.find("fraction.helipr:2: time '1317357625657632000.5' is not integer"),
            std::string::npos)
      << helipr;
}

TEST(TrajectoryFormats, RejectsAReflectionNamingItsDeterminant) {
  const std::string message =
      parseErrorOf(writeTempFile("mirror.kitti", "1 0 0 0 0 1 0 0 0 0 -1 0\n"));
  EXPECT_NE(message.find("mirror.kitti:1:"), std::string::npos) << message;
  EXPECT_NE(message.find("det R = -1"), std::string::npos) << message;
}

TEST(TrajectoryFormats, RejectsPositionsBeyondAnyMap) {
  const std::string message =
      parseErrorOf(writeTempFile("far.tum", "0 0 0 0 0 0 0 1\n0.1 1e20 0 0 0 0 0 1\n"));
  EXPECT_NE(message.find("far.tum:2:"), std::string::npos) << message;
  EXPECT_NE(message.find("1e+20"), std::string::npos) << message;
  // Coordinates of a UTM map are fine.
  EXPECT_EQ(readTrajectory(writeTempFile("utm.tum", "0 4.5e6 5.4e6 30 0 0 0 1\n")).size(), 1u);
}

TEST(TrajectoryFormats, SkipsAByteOrderMark) {
  const Trajectory t = readTrajectory(writeTempFile("bom.tum",
                                                    "\xEF\xBB\xBF"
                                                    "0 1 2 3 0 0 0 1\n"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t[0].T_world_body.translation().x(), 1.0);
}

// Form feeds and vertical tabs are white space as blanks are: such a line is blank, and they
// separate fields (a line of them alone gave no fields, read past the end; found by fuzzing).
TEST(TrajectoryFormats, EveryKindOfWhiteSpaceIsWhiteSpace) {
  const std::string path = writeTempFile("ws.tum", " \f\n0\v1 2 3\f0 0 0 1\f\n\v\n");
  const Trajectory t = readTrajectory(path);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].T_world_body.translation(), Vector3(1, 2, 3));
  EXPECT_EQ(readScrPoses(path).size(), 1u);
}

TEST(TrajectoryFormats, ReadsAPipeWithAutoDetection) {
  // A pipe can be read once only (`lcl eval --est <(...)`): detection must not read it first.
  const std::string fifo = tempPath("pipe.tum");
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&fifo] { std::ofstream(fifo) << "0 1 2 3 0 0 0 1\n0.1 2 2 3 0 0 0 1\n"; });
  TrajectoryFormat format = TrajectoryFormat::kAuto;
  const Trajectory t = readTrajectory(fifo, {}, &format);
  writer.join();
  std::remove(fifo.c_str());
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(format, TrajectoryFormat::kTum);
}

TEST(TrajectoryFormats, ADirectoryIsAnErrorNamingIt) {
  try {
    readTrajectory(::testing::TempDir());
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryFormats, QuotesBinaryAndLongTokensShortAndPrintable) {
  const std::string message = parseErrorOf(
      writeTempFile("binary.tum", "0 1 2 3 0 0 0 \x01" + std::string(5000, 'x') + "\n"));
  EXPECT_NE(message.find("\\x01"), std::string::npos) << message;
  EXPECT_LT(message.size(), 400u);
}

TEST(TrajectoryFormats, RejectsBadOptionsAndAutoWriter) {
  TrajectoryReadOptions options;
  options.kitti_frame_period_s = 0.0;
  EXPECT_THROW(options.validate(), InvalidArgument);
  EXPECT_THROW(writeTrajectory(tempPath("x.txt"), sampleTrajectory(1), TrajectoryFormat::kAuto),
               InvalidArgument);
}

TEST(TrajectoryFormats, FailedWriteLeavesNothingBehind) {
  const std::string path = ::testing::TempDir() + "no_such_dir_lcl/out.tum";
  EXPECT_THROW(writeTrajectory(path, sampleTrajectory(2), TrajectoryFormat::kTum), Error);
  EXPECT_FALSE(testing_util::fileExists(path));
  EXPECT_FALSE(testing_util::fileExists(path + ".tmp"));
}

}  // namespace
}  // namespace lcl::io
