// Anchor consensus: T_world_odom from SCR poses, robust to wrong first ones.
#include <gtest/gtest.h>

#include <random>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/anchor.hpp"

namespace lcl::frontends {
namespace {

Vector6 tangent(double wz, double vx, double vy) {
  Vector6 xi;
  xi << 0, 0, wz, vx, vy, 0;
  return xi;
}

/// Eight samples 15 frames apart on a gently curving drive; SCR = truth * small noise.
std::vector<AnchorSample> samples(const SE3& T_world_odom) {
  std::vector<AnchorSample> out;
  SE3 T_odom_body;
  for (int k = 0; k < 8; ++k) {
    const SE3 noise = SE3::Exp(tangent(0.01 * ((k % 3) - 1), 0.3 * ((k % 2) ? 1 : -1), 0.2));
    out.push_back(
        {static_cast<std::size_t>(15 * k), T_odom_body, T_world_odom * T_odom_body * noise});
    T_odom_body = T_odom_body * SE3::Exp(tangent(0.05, 15.0, 0.0));
  }
  return out;
}

const SE3 kTruth = SE3::Exp((Vector6() << 0.01, -0.02, 1.2, 100.0, -50.0, 3.0).finished());

TEST(Anchor, RecoversTheWorldFrameFromAgreeingSamples) {
  const AnchorResult result = estimateAnchor(samples(kTruth), AnchorParams{});
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.inlier_frames.size(), 8u);
  EXPECT_LT((result.T_world_odom.translation() - kTruth.translation()).norm(), 0.5);
  EXPECT_LT(result.T_world_odom.rotation().between(kTruth.rotation()).angle(), 0.02);
}

TEST(Anchor, OutvotesABurstOfMutuallyConsistentWrongFirstPoses) {
  // The first three SCR poses are all 10 m and 0.3 rad off in the same way (one wrong place).
  std::vector<AnchorSample> s = samples(kTruth);
  const SE3 wrong = SE3::Exp(tangent(0.3, 10.0, -4.0));
  for (int k = 0; k < 3; ++k) s[k].T_world_body = wrong * s[k].T_world_body;
  const AnchorResult result = estimateAnchor(s, AnchorParams{});
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.inlier_frames, (std::vector<std::size_t>{45, 60, 75, 90, 105}));
  EXPECT_LT((result.T_world_odom.translation() - kTruth.translation()).norm(), 0.5);
}

TEST(Anchor, SpreadSamplesFixTheRotationThroughTheirPositions) {
  // Four samples 50 m apart whose SCR positions are right to 0.5 m but whose SCR rotations
  // all err by 0.015 rad of yaw, which the chordal mean keeps: the positions, 150 m apart,
  // tell the rotation to a tenth of that.
  std::vector<AnchorSample> s;
  SE3 T_odom_body;
  for (int k = 0; k < 4; ++k) {
    const SE3 T_world_body = kTruth * T_odom_body;
    s.push_back({static_cast<std::size_t>(50 * k), T_odom_body,
                 SE3(T_world_body.rotation() * SO3::Exp(Vector3(0.0, 0.0, 0.015)),
                     T_world_body.translation() + Vector3(0.5 * (k % 2 ? 1 : -1), 0.3, 0.0))});
    T_odom_body = T_odom_body * SE3::Exp(tangent(0.02, 50.0, 0.0));
  }
  AnchorParams params;
  params.num_samples = 4;
  params.min_inliers = 3;
  const AnchorResult result = estimateAnchor(s, params);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.inlier_frames.size(), 4u);
  EXPECT_LT(result.T_world_odom.rotation().between(kTruth.rotation()).angle(), 0.003);
  for (const AnchorSample& sample : s) {
    EXPECT_LT(((result.T_world_odom * sample.T_odom_body).translation() -
               sample.T_world_body.translation())
                  .norm(),
              1.0);
  }
}

TEST(Anchor, EveryReportedInlierAgreesWithTheResult) {
  // Random drives with noise of 1 m and 0.02 rad per axis and a wrong sample now and then,
  // samples 30 m apart (a proposal's rotation error then moves the farthest by about 3 m): the
  // frames reported as inliers (they get priors) agree with the returned frame, and there are
  // enough of them. A fit checked only against one proposal's inliers could keep one of three.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  AnchorParams params;
  params.num_samples = 4;
  params.min_inliers = 3;
  int found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<AnchorSample> s;
    SE3 T_odom_body;
    for (int k = 0; k < params.num_samples; ++k) {
      Vector6 noise;
      noise << 0.02 * normal(rng), 0.02 * normal(rng), 0.02 * normal(rng), normal(rng), normal(rng),
          normal(rng);
      if (trial % 5 == 0 && k == 1) noise.tail<3>() += Vector3(8.0, 0.0, 0.0);
      s.push_back({static_cast<std::size_t>(50 * k), T_odom_body,
                   SE3::Exp(noise) * (kTruth * T_odom_body)});
      T_odom_body = T_odom_body * SE3::Exp(tangent(0.3 * normal(rng), 30.0, 0.0));
    }
    const AnchorResult result = estimateAnchor(s, params);
    if (!result.found) continue;
    ++found;
    EXPECT_GE(result.inlier_frames.size(), 3u) << "trial " << trial;
    for (std::size_t frame : result.inlier_frames) {
      const AnchorSample& sample = s[frame / 50];
      const SE3 T_world_body = result.T_world_odom * sample.T_odom_body;
      EXPECT_LE((T_world_body.translation() - sample.T_world_body.translation()).norm(),
                params.translation_tol_m)
          << "trial " << trial << ", frame " << frame;
      EXPECT_LE(T_world_body.rotation().between(sample.T_world_body.rotation()).angle(),
                params.rotation_tol_rad)
          << "trial " << trial << ", frame " << frame;
    }
  }
  EXPECT_GT(found, 50);  // 75: the test is not vacuous
}

TEST(Anchor, ReportsNoConsensus) {
  std::vector<AnchorSample> s = samples(kTruth);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].T_world_body = SE3::Exp(tangent(0.5 * k, 20.0 * k, 0.0)) * s[k].T_world_body;
  }
  const AnchorResult result = estimateAnchor(s, AnchorParams{});
  EXPECT_FALSE(result.found);
  EXPECT_NE(result.message.find("no consensus"), std::string::npos);
}

TEST(Anchor, ValidatesItsParameters) {
  AnchorParams params;
  params.min_inliers = 9;
  EXPECT_THROW(params.validate(), InvalidArgument);
  params = AnchorParams{};
  params.translation_tol_m = 0.0;
  EXPECT_THROW(estimateAnchor({}, params), InvalidArgument);
}

}  // namespace
}  // namespace lcl::frontends
