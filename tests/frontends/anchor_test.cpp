// Anchor consensus: T_world_odom from SCR poses, robust to wrong first ones.
#include <gtest/gtest.h>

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
