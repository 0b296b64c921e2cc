// Association by time, explicit extrinsics and loop-closure files.
#include <gtest/gtest.h>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/association.hpp"
#include "lcl/io/extrinsics.hpp"
#include "lcl/io/loops.hpp"
#include "trajectory_test_util.hpp"

namespace lcl::io {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
using testing_util::samplePose;
using testing_util::writeTempFile;

TEST(AssociateByTime, PairsNearestWithinTolerance) {
  const std::vector<double> a = {0.0, 0.1, 0.2, 0.3, 0.4};
  const std::vector<double> b = {0.005, 0.098, 0.25, 0.31, 0.9};
  AssociationParams params;
  params.max_time_difference_s = 0.015;
  EXPECT_EQ(associateByTime(a, b, params), (Pairs{{0, 0}, {1, 1}, {3, 3}}));
}

TEST(AssociateByTime, NeverPairsByIndex) {
  // b starts three frames later: row k of a is row k - 3 of b.
  const std::vector<double> a = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<double> b = {0.3, 0.4, 0.5, 0.6};
  EXPECT_EQ(associateByTime(a, b), (Pairs{{3, 0}, {4, 1}, {5, 2}}));
}

TEST(AssociateByTime, KeepsOnlyTheNearestWhenSeveralPickOneAndStaysMonotone) {
  // a runs at twice b's rate: 0.00, 0.05, 0.10 all pick b = 0.0 or 0.1.
  const std::vector<double> a = {0.0, 0.049, 0.1, 0.151, 0.2};
  const std::vector<double> b = {0.0, 0.1, 0.2};
  AssociationParams params;
  params.max_time_difference_s = 0.06;
  const Pairs pairs = associateByTime(a, b, params);
  EXPECT_EQ(pairs, (Pairs{{0, 0}, {2, 1}, {4, 2}}));
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    EXPECT_LT(pairs[k - 1].first, pairs[k].first);
    EXPECT_LT(pairs[k - 1].second, pairs[k].second);
  }
}

// A time given twice pairs its first copy, whether the frame comes just before or just after.
TEST(AssociateByTime, ARepeatedTimePairsItsFirstCopy) {
  const std::vector<double> repeated = {0.9, 1.0, 1.0, 1.0, 1.2};
  EXPECT_EQ(associateByTime({0.99}, repeated), (Pairs{{0, 1}}));
  EXPECT_EQ(associateByTime({1.01}, repeated), (Pairs{{0, 1}}));
  EXPECT_EQ(associateByTime({1.0}, repeated), (Pairs{{0, 1}}));
  EXPECT_EQ(nearestIndex(repeated, 1.01), 1u);
  EXPECT_EQ(nearestIndex(repeated, 1.15), 4u);
  EXPECT_EQ(nearestIndex(repeated, -5.0), 0u);
  EXPECT_EQ(nearestIndex(repeated, 5.0), 4u);
}

TEST(AssociateByTime, RejectsUnsortedInputAndBadTolerance) {
  EXPECT_THROW(associateByTime({0.0, 0.2, 0.1}, {0.0}), InvalidArgument);
  EXPECT_THROW(associateByTime({0.0}, {0.0, std::nan("")}), InvalidArgument);
  AssociationParams params;
  params.max_time_difference_s = -1.0;
  EXPECT_THROW(associateByTime({0.0}, {0.0}, params), InvalidArgument);
  EXPECT_TRUE(associateByTime({0.0}, {}).empty());
}

TEST(Extrinsics, WorldFromOdomMapsFirstPoseOntoGroundTruth) {
  Trajectory odom;
  for (int k = 0; k < 5; ++k) odom.push_back({0.1 * k, samplePose(k)});
  const SE3 T_world_first = samplePose(9);
  const SE3 T_world_odom = worldFromOdomByFirstPose(T_world_first, odom);
  const Trajectory world = applyWorldFromOdom(T_world_odom, odom);
  EXPECT_TRUE(world[0].T_world_body.isApprox(T_world_first, 1e-12));
  // Relative motion is unchanged.
  EXPECT_TRUE(world[1]
                  .T_world_body.between(world[4].T_world_body)
                  .isApprox(odom[1].T_world_body.between(odom[4].T_world_body), 1e-9));
  EXPECT_THROW(worldFromOdomByFirstPose(T_world_first, {}), InvalidArgument);
}

TEST(Extrinsics, BodyExtrinsicIsComposedOnTheRight) {
  const Trajectory slam = {{0.0, samplePose(2)}};
  const SE3 T_bodySlam_bodyScr(SO3::Exp(Vector3(0.1, 0, 0)), Vector3(0, 0, 1));
  const Trajectory scr_frame = applyBodyExtrinsic(slam, T_bodySlam_bodyScr);
  const Vector3 p_scr(1, 2, 3);
  EXPECT_TRUE((scr_frame[0].T_world_body * p_scr)
                  .isApprox(slam[0].T_world_body * (T_bodySlam_bodyScr * p_scr), 1e-12));
}

TEST(Extrinsics, PinSlamNcltBodyIsXMinusYMinusZPlusOffset) {
  const SE3 T_ncltBody_pinBody = ncltBodyFromPinSlamBody();
  const Vector3 p_nclt(1.0, 2.0, 3.0);
  const Vector3 p_pin = T_ncltBody_pinBody.inverse() * p_nclt;
  EXPECT_TRUE(p_pin.isApprox(Vector3(1.0, -2.0, -3.0 + 0.957), 1e-12)) << p_pin.transpose();
}

// A loop between SLAM body poses, moved to the SCR body: consistent with the moved poses, and
// every perturbation of it has the same whitened error as before.
TEST(Extrinsics, ALoopMovedToTheScrBodyKeepsItsPosesAndItsWhitenedError) {
  const SE3 E(SO3::Exp(Vector3(0.4, -1.1, 2.0)), Vector3(0.3, -0.2, 0.957));
  const SE3 T_world_i = samplePose(3), T_world_j = samplePose(4);
  LoopClosure loop;
  loop.i = 1;
  loop.j = 7;
  loop.T_i_j = T_world_i.between(T_world_j);
  Matrix6 A = Matrix6::Random();
  loop.information = A * A.transpose() + Matrix6::Identity();
  const LoopClosure moved = applyBodyExtrinsic(std::vector<LoopClosure>{loop}, E).at(0);
  EXPECT_EQ(moved.j, 7u);
  EXPECT_TRUE(moved.T_i_j.isApprox((T_world_i * E).between(T_world_j * E), 1e-12));
  const Vector6 xi = (Vector6() << 0.01, -0.02, 0.03, 0.1, 0.2, -0.3).finished();
  // The SLAM-body error xi is the SCR-body error Ad_E^-1 xi of the same perturbed pose.
  const SE3 T_perturbed = E.inverse() * (loop.T_i_j * SE3::Exp(xi)) * E;
  const Vector6 xi_moved = moved.T_i_j.between(T_perturbed).Log();
  EXPECT_TRUE(xi_moved.isApprox(E.inverse().Adjoint() * xi, 1e-9));
  EXPECT_NEAR(xi_moved.dot(moved.information * xi_moved), xi.dot(loop.information * xi), 1e-9);
}

TEST(Extrinsics, ParsesABodyExtrinsicOrItsName) {
  const SE3 E = parseBodyExtrinsic("0.1 -0.2 0.957 0 0 0.7071 0.7071");
  EXPECT_TRUE(E.translation().isApprox(Vector3(0.1, -0.2, 0.957)));
  EXPECT_NEAR(E.rotation().angle(), kPi / 2, 1e-4);
  EXPECT_TRUE(parseBodyExtrinsic("nclt-pin-slam").isApprox(ncltBodyFromPinSlamBody().inverse()));
  const auto message = [](const std::string& text) {
    try {
      parseBodyExtrinsic(text);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("1 2 3").find("body extrinsic '1 2 3': 3 numbers (expected 'tx ty tz qx qy "
                                  "qz qw' or nclt-pin-slam)"),
            std::string::npos);
  EXPECT_NE(message("0 0 0 0 0 0 x").find("'x' is not a finite number"), std::string::npos);
  EXPECT_NE(message("0x1 0 0 0 0 0 1").find("'0x1' is not a finite number"), std::string::npos);
  EXPECT_NE(message("0 0 0 0 0 0 nan").find("'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(message("0 0 0 0 0 0 2").find("quaternion norm 2 is not 1"), std::string::npos);
  EXPECT_NE(message("pin-slam").find("'pin-slam' is not a finite number"), std::string::npos);
  EXPECT_NE(message("1e300 0 0 0 0 0 1").find("translation 1e+300 m is beyond 1e8 m"),
            std::string::npos)
      << message("1e300 0 0 0 0 0 1");
}

TEST(LoopClosures, ReadsEdgesAndPermutesInformation) {
  // Information diagonal in g2o order [tx ty tz rx ry rz] = [1 2 3 10 20 30], plus one
  // translation-rotation coupling (tx, rx) = 0.5.
  const std::string path = writeTempFile(
      "loops.g2o",
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 12 480 1 2 3 0 0 0 1  1 0 0 0.5 0 0  2 0 0 0 0  3 0 0 0  10 0 0  20 0  30\n");
  const std::vector<LoopClosure> loops = readLoopClosures(path);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].i, 12u);
  EXPECT_EQ(loops[0].j, 480u);
  EXPECT_EQ(loops[0].T_i_j.translation(), Vector3(1, 2, 3));
  const Vector6 diagonal = loops[0].information.diagonal();
  EXPECT_EQ(diagonal, (Vector6() << 10, 20, 30, 1, 2, 3).finished());  // [omega; v]
  EXPECT_EQ(loops[0].information(0, 3), 0.5);
  EXPECT_EQ(loops[0].information(3, 0), 0.5);
}

TEST(LoopClosures, RejectsBadLinesNamingTheLineAndTheProblem) {
  const std::string info = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"EDGE_SE3:QUAT 1 2 0 0 0 0 0 0 1\n", "and 21 information entries, got 10 columns"},
      {"EDGE_SE3:QUAT 1 1 0 0 0 0 0 0 1" + info, "loop closure from a frame to itself"},
      {"EDGE_SE3:QUAT -1 2 0 0 0 0 0 0 1" + info, "frame index '-1' is not an integer >= 0"},
      {"EDGE_SE2 1 2 0 0 0\n", "unexpected tag 'EDGE_SE2'"},
      {"EDGE_SE3:QUAT 1 2 0 0 0 0 0 0 1 -1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n",
       "information matrix is not positive definite"},
      {"EDGE_SE3:QUAT 1 2 0 0 0 0 0 0 2" + info, "quaternion norm 2 is not 1"}};
  for (const auto& [line, problem] : cases) {
    const std::string path = writeTempFile("bad_loops.g2o", "# a comment first\n" + line);
    try {
      readLoopClosures(path);
      ADD_FAILURE() << "no error for " << line;
    } catch (const ParseError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path + ":2: ", 0), 0u) << message;
      EXPECT_NE(message.find(problem), std::string::npos) << message;
    }
  }
  EXPECT_TRUE(readLoopClosures(writeTempFile("l7.g2o", "")).empty());
  // A line of white space other than blanks and tabs (a form feed, a vertical tab) is blank:
  // it was a line of no fields, read past the end (found by fuzzing).
  EXPECT_TRUE(readLoopClosures(writeTempFile("l7f.g2o", " \f\n\v\n")).empty());
}

TEST(LoopClosures, KeepTheirLineAndNameTheColumnOfABadNumber) {
  const std::string info = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  const std::vector<LoopClosure> loops = readLoopClosures(
      writeTempFile("l8.g2o", "# header\n\nEDGE_SE3:QUAT 1 2 0 0 0 0 0 0 1" + info));
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].line, 3u);
  try {
    readLoopClosures(writeTempFile("l9.g2o", "EDGE_SE3:QUAT 1 2 0 0 nan 0 0 0 1" + info));
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    // Fields: tag, i, j, x, y, z: the NaN is the sixth.
    EXPECT_NE(std::string(e.what()).find("l9.g2o:1: column 6 'nan'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lcl::io
