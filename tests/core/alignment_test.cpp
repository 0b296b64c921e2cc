// alignRigid: exact recovery from noiseless points, weights, degenerate and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lcl/core/alignment.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/testing/random_poses.hpp"

namespace {

using lcl::SE3;
using lcl::Vector3;

std::vector<Vector3> randomPoints(std::mt19937& rng, int n, double half_extent) {
  std::vector<Vector3> points;
  for (int k = 0; k < n; ++k) points.push_back(lcl::testing::randomVector<3>(rng, half_extent));
  return points;
}

/// Points or poses of frame b, in frame a.
template <class T>
std::vector<T> transformed(const SE3& T_a_b, const std::vector<T>& x_b) {
  std::vector<T> x_a;
  for (const T& x : x_b) x_a.push_back(T_a_b * x);
  return x_a;
}

TEST(AlignRigidTest, RecoversRandomTransformsExactly) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 100; ++trial) {
    const SE3 T_a_b = lcl::testing::randomPose(rng, 100.0, 3.1);
    const std::vector<Vector3> p_b = randomPoints(rng, 3 + trial % 20, 20.0);
    const SE3 estimate = lcl::alignRigid(transformed(T_a_b, p_b), p_b);
    EXPECT_TRUE(estimate.isApprox(T_a_b, 1e-9)) << estimate << " vs " << T_a_b;
  }
}

TEST(AlignRigidTest, RecoversRotationsNearPi) {
  std::mt19937 rng(2);
  for (const auto& hard : lcl::testing::hardPoses()) {
    const std::vector<Vector3> p_b = randomPoints(rng, 10, 5.0);
    EXPECT_TRUE(lcl::alignRigid(transformed(hard.T, p_b), p_b).isApprox(hard.T, 1e-9)) << hard.name;
  }
}

TEST(AlignRigidTest, ZeroWeightsIgnoreOutliers) {
  std::mt19937 rng(4);
  const SE3 T_a_b = lcl::testing::randomPose(rng, 10.0, 2.0);
  const std::vector<Vector3> p_b = randomPoints(rng, 30, 10.0);
  std::vector<Vector3> p_a = transformed(T_a_b, p_b);
  std::vector<double> weights(p_b.size(), 2.5);
  for (int k = 0; k < 5; ++k) {
    p_a[k] += Vector3(50.0, -20.0, 7.0);
    weights[k] = 0.0;
  }
  EXPECT_TRUE(lcl::alignRigid(p_a, p_b, &weights).isApprox(T_a_b, 1e-9));
  EXPECT_FALSE(lcl::alignRigid(p_a, p_b).isApprox(T_a_b, 1e-3));  // unweighted is pulled off
}

TEST(AlignRigidTest, WeightedSolutionMinimizesWeightedCost) {
  std::mt19937 rng(8);
  const SE3 T_a_b = lcl::testing::randomPose(rng, 10.0, 2.0);
  const std::vector<Vector3> p_b = randomPoints(rng, 40, 10.0);
  std::vector<Vector3> p_a = transformed(T_a_b, p_b);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> weight(0.1, 3.0);
  std::vector<double> weights;
  for (Vector3& p : p_a) {
    p += Vector3(noise(rng), noise(rng), noise(rng));
    weights.push_back(weight(rng));
  }
  const SE3 estimate = lcl::alignRigid(p_a, p_b, &weights);
  const auto cost = [&](const SE3& T) {
    double c = 0.0;
    for (std::size_t k = 0; k < p_b.size(); ++k)
      c += weights[k] * (p_a[k] - T * p_b[k]).squaredNorm();
    return c;
  };
  const double best = cost(estimate);
  for (int i = 0; i < 6; ++i) {
    for (const double h : {1e-4, -1e-4}) {
      EXPECT_GT(cost(estimate.retract(h * lcl::Vector6::Unit(i))), best);
    }
  }
}

TEST(AlignRigidTest, BadInputsThrow) {
  const std::vector<Vector3> three = {Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0)};
  const std::vector<Vector3> two = {Vector3(0, 0, 0), Vector3(1, 0, 0)};
  EXPECT_THROW(lcl::alignRigid(three, two), lcl::InvalidArgument);
  EXPECT_THROW(lcl::alignRigid(two, two), lcl::InvalidArgument);
  const std::vector<double> wrong_count = {1.0, 1.0};
  EXPECT_THROW(lcl::alignRigid(three, three, &wrong_count), lcl::InvalidArgument);
  const std::vector<double> negative = {1.0, -1.0, 1.0};
  EXPECT_THROW(lcl::alignRigid(three, three, &negative), lcl::InvalidArgument);
  const std::vector<double> zeros = {0.0, 0.0, 0.0};
  EXPECT_THROW(lcl::alignRigid(three, three, &zeros), lcl::InvalidArgument);
  std::vector<Vector3> with_nan = three;
  with_nan[1].x() = NAN;
  EXPECT_THROW(lcl::alignRigid(with_nan, three), lcl::NumericalError);
  EXPECT_THROW(lcl::alignRigid(three, with_nan), lcl::NumericalError);
}

// A car on a straight road, or standing still: the positions fix at most the road's direction,
// and the orientations the rest.
TEST(AlignRigidTest, PosesOnOneLineOrAtOnePointTakeTheRotationFromTheirOrientations) {
  std::mt19937 rng(40);
  const SE3 T_a_b = SE3::Exp((lcl::Vector6() << 0.7, -0.2, 0.3, 15.0, -4.0, 2.0).finished());
  std::vector<SE3> on_a_line, at_a_point;
  for (int k = 0; k < 60; ++k) {
    const SE3 turned = lcl::testing::randomPose(rng, 0.0, 0.3);
    on_a_line.push_back(SE3(turned.rotation(), Vector3(1.5 * k, 0.0, 0.0)));
    at_a_point.push_back(SE3(turned.rotation(), Vector3(3.0, -2.0, 1.0)));
  }
  for (const auto& T_b : {on_a_line, at_a_point}) {
    const SE3 estimate = lcl::alignRigid(transformed(T_a_b, T_b), T_b);
    EXPECT_TRUE(estimate.isApprox(T_a_b, 1e-9)) << estimate << " vs " << T_a_b;
  }
  // A straight drive with 5 cm of independent lateral noise in each: the orientations hold
  // the roll to 0.04 rad, where the position-only fit takes it from the noise (2.4 rad off).
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<SE3> noisy_b, noisy_a;
  for (int k = 0; k < 200; ++k) {
    const SE3 turned = lcl::testing::randomPose(rng, 0.0, 0.3);
    noisy_b.push_back(SE3(turned.rotation(), Vector3(1.0 * k, noise(rng), noise(rng))));
    const SE3 b_elsewhere(turned.rotation(), Vector3(1.0 * k, noise(rng), noise(rng)));
    noisy_a.push_back(T_a_b * b_elsewhere);  // the same orientation, other lateral noise
  }
  const SE3 noisy_fit = lcl::alignRigid(noisy_a, noisy_b);
  EXPECT_LT(noisy_fit.rotation().between(T_a_b.rotation()).angle(), 0.1) << noisy_fit;
  std::vector<Vector3> p_noisy_a, p_noisy_b;
  for (int k = 0; k < 200; ++k) {
    p_noisy_a.push_back(noisy_a[k].translation());
    p_noisy_b.push_back(noisy_b[k].translation());
  }
  const SE3 positions_only = lcl::alignRigid(p_noisy_a, p_noisy_b);
  EXPECT_GT(positions_only.rotation().between(T_a_b.rotation()).angle(), 1.0);  // the noise's
  // Elsewhere the positions decide, as in the point version: tilted orientations move the
  // result by about 1e-6 only.
  std::vector<SE3> spread;
  for (const Vector3& p : randomPoints(rng, 20, 10.0)) {
    spread.push_back(SE3(lcl::testing::randomPose(rng, 0.0, 3.0).rotation(), p));
  }
  std::vector<Vector3> p_spread;
  for (const SE3& T : spread) p_spread.push_back(T.translation());
  std::vector<SE3> moved = transformed(T_a_b, spread);
  for (SE3& T : moved) T = T * SE3::Exp((lcl::Vector6() << 0.1, 0, 0, 0, 0, 0).finished());
  EXPECT_TRUE(lcl::alignRigid(moved, spread)
                  .isApprox(lcl::alignRigid(transformed(T_a_b, p_spread), p_spread), 1e-5));
  EXPECT_THROW(lcl::alignRigid(moved, std::vector<SE3>(spread.begin(), spread.end() - 1)),
               lcl::InvalidArgument);
}

}  // namespace
