// Every factor's analytic Jacobians against central differences through retract: at the hard
// poses (identity, 1e-8 rad, near pi, 100 m / > 1 rad), with residuals near pi, and at 150
// seeded random points with large residuals.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/loop_closure_factor.hpp"
#include "lcl/factors/position_prior_factor.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/factors/scr_prior_factor.hpp"
#include "lcl/testing/factor_testing.hpp"

namespace {

using lcl::NoiseModel;
using lcl::SE3;
using lcl::SO3;
using lcl::Values;
using lcl::Vector3;
using lcl::Vector6;
using lcl::symbols::X;

constexpr double kTol = 1e-6;
constexpr int kRandomTrials = 150;

// A pair of poses (a, b) with a name for failure messages.
struct PosePair {
  std::string name;
  SE3 a;
  SE3 b;
};

// Hard poses paired with a nearby and a far pose, then seeded random pairs (100 m, 3 rad).
std::vector<PosePair> posePairs() {
  std::mt19937 rng(2024);
  std::vector<PosePair> pairs;
  for (const auto& hard : lcl::testing::hardPoses()) {
    pairs.push_back({hard.name + "/identity", hard.T, hard.T});
    pairs.push_back(
        {hard.name + "/near", hard.T, hard.T * lcl::testing::randomPose(rng, 0.5, 0.3)});
    pairs.push_back({hard.name + "/far", hard.T, lcl::testing::randomPose(rng, 100.0, 3.1)});
    pairs.push_back({hard.name + "/swapped", lcl::testing::randomPose(rng, 100.0, 3.1), hard.T});
  }
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    pairs.push_back({"random " + std::to_string(trial), lcl::testing::randomPose(rng, 100.0, 3.1),
                     lcl::testing::randomPose(rng, 100.0, 3.1)});
  }
  return pairs;
}

// Poses whose residual against the identity is near pi (margins 1e-3 .. 1e-6), near 0 and large.
std::vector<lcl::testing::HardPose> residualPoses() { return lcl::testing::hardPoses(); }

// The step of the central difference: below the pi margin of the residual's rotation, so that
// the numerical derivative of a Log does not cross the wrap.
double stepFor(const lcl::NoiseModelFactor& factor, const Values& values) {
  const lcl::VectorX r = factor.unwhitenedError(values);
  if (r.size() != 6) return 1e-6;
  return std::min(1e-6, 0.25 * (lcl::kPi - r.head<3>().norm()));
}

::testing::AssertionResult jacobiansNear(const lcl::NoiseModelFactor& factor,
                                         const Values& values) {
  return lcl::testing::factorJacobiansNear(factor, values, kTol, stepFor(factor, values));
}

NoiseModel poseNoise() {
  Vector6 sigmas;
  sigmas << 0.01, 0.02, 0.03, 0.1, 0.2, 0.3;
  return NoiseModel::Diagonal(sigmas);
}

Values twoPoses(const SE3& T_world_i, const SE3& T_world_j) {
  Values values;
  values.insert(X(0), T_world_i);
  values.insert(X(1), T_world_j);
  return values;
}

Values onePose(const SE3& T_world_body) {
  Values values;
  values.insert(X(0), T_world_body);
  return values;
}

TEST(FactorJacobiansTest, PriorFactor) {
  for (const PosePair& pair : posePairs()) {
    SCOPED_TRACE(pair.name);
    EXPECT_TRUE(jacobiansNear(lcl::PriorFactor(X(0), pair.a, poseNoise()), onePose(pair.b)));
  }
  for (const auto& hard : residualPoses()) {  // residual = Log(hard.T)
    SCOPED_TRACE(hard.name);
    EXPECT_TRUE(jacobiansNear(lcl::PriorFactor(X(0), SE3(), poseNoise()), onePose(hard.T)));
  }
}

TEST(FactorJacobiansTest, BetweenFactor) {
  std::mt19937 rng(5);
  for (const PosePair& pair : posePairs()) {
    SCOPED_TRACE(pair.name);
    const SE3 T_i_j = lcl::testing::randomPose(rng, 20.0, 3.0);
    EXPECT_TRUE(jacobiansNear(lcl::BetweenFactor(X(0), X(1), T_i_j, poseNoise()),
                              twoPoses(pair.a, pair.b)));
  }
  for (const auto& hard : residualPoses()) {  // residual = Log(hard.T)
    SCOPED_TRACE(hard.name);
    const SE3 T_world_i = lcl::testing::randomPose(rng, 50.0, 3.0);
    const SE3 T_i_j = lcl::testing::randomPose(rng, 20.0, 3.0);
    const lcl::BetweenFactor factor(X(0), X(1), T_i_j, poseNoise());
    EXPECT_TRUE(jacobiansNear(factor, twoPoses(T_world_i, T_world_i * T_i_j * hard.T)));
  }
}

TEST(FactorJacobiansTest, LoopClosureFactor) {
  std::mt19937 rng(6);
  for (const PosePair& pair : posePairs()) {
    SCOPED_TRACE(pair.name);
    const SE3 T_i_j = lcl::testing::randomPose(rng, 20.0, 3.0);
    const lcl::LoopClosureFactor factor(X(0), X(1), T_i_j, poseNoise());
    EXPECT_TRUE(jacobiansNear(factor, twoPoses(pair.a, pair.b)));
  }
}

TEST(FactorJacobiansTest, PositionPriorFactor) {
  std::mt19937 rng(7);
  const NoiseModel noise = NoiseModel::Diagonal(Vector3(0.5, 1.0, 2.0));
  for (const PosePair& pair : posePairs()) {
    SCOPED_TRACE(pair.name);
    EXPECT_FACTOR_JACOBIANS_NEAR(lcl::PositionPriorFactor(X(0), pair.a.translation(), noise),
                                 onePose(pair.b), kTol);
    const Vector3 p_world = lcl::testing::randomVector<3>(rng, 100.0);
    EXPECT_FACTOR_JACOBIANS_NEAR(lcl::PositionPriorFactor(X(0), p_world, noise), onePose(pair.b),
                                 kTol);
  }
}

TEST(FactorJacobiansTest, ScrPriorFactor) {
  lcl::ScrFit fit;
  fit.inlier_ratio = 0.5;
  fit.inlier_rmse = 0.7;
  fit.num_points = 1000;
  const auto model = lcl::ScrCovarianceModel::ScaledBase();
  for (const PosePair& pair : posePairs()) {
    SCOPED_TRACE(pair.name);
    EXPECT_TRUE(jacobiansNear(lcl::ScrPriorFactor(X(0), pair.a, fit, model), onePose(pair.b)));
  }
  for (const auto& hard : residualPoses()) {
    SCOPED_TRACE(hard.name);
    EXPECT_TRUE(jacobiansNear(lcl::ScrPriorFactor(X(0), SE3(), fit, model), onePose(hard.T)));
  }
}

// The checker must catch a Jacobian that is right only at zero error (GTSAM's prior, J = I).
class IdentityJacobianPrior final : public lcl::UnaryFactor<6, SE3> {
 public:
  IdentityJacobianPrior(const SE3& T_meas, NoiseModel noise)
      : UnaryFactor(X(0), std::move(noise)), T_meas_(T_meas) {}
  Residual evaluateError(const SE3& T, Jacobian1* J) const override {
    if (J) J->setIdentity();
    return T_meas_.between(T).Log();
  }

 private:
  SE3 T_meas_;
};

TEST(FactorJacobiansTest, CheckerRejectsSmallErrorOnlyJacobian) {
  const IdentityJacobianPrior factor(SE3(), poseNoise());
  EXPECT_TRUE(lcl::testing::factorJacobiansNear(factor, onePose(SE3()), kTol));
  const SE3 far(SO3::Exp(Vector3(0.4, -0.3, 0.8)), Vector3(3.0, 1.0, -2.0));
  const ::testing::AssertionResult result =
      lcl::testing::factorJacobiansNear(factor, onePose(far), kTol);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("x0"), std::string::npos) << result.message();
}

TEST(FactorJacobiansTest, NumericalJacobiansHaveOneBlockPerKey) {
  const lcl::BetweenFactor factor(X(0), X(1), SE3(), poseNoise());
  const auto J = lcl::testing::numericalJacobians(factor, twoPoses(SE3(), SE3()));
  ASSERT_EQ(J.size(), 2u);
  EXPECT_TRUE(J[0].isApprox(-Eigen::MatrixXd::Identity(6, 6), 1e-8));
  EXPECT_TRUE(J[1].isApprox(Eigen::MatrixXd::Identity(6, 6), 1e-8));
}

TEST(FactorNoiseTest, DimensionMismatchThrows) {
  const NoiseModel three = NoiseModel::Isotropic(3, 1.0);
  EXPECT_THROW(lcl::PriorFactor(X(0), SE3(), three), lcl::InvalidArgument);
  EXPECT_THROW(lcl::BetweenFactor(X(0), X(1), SE3(), three), lcl::InvalidArgument);
  EXPECT_THROW(lcl::LoopClosureFactor(X(0), X(1), SE3(), three), lcl::InvalidArgument);
  EXPECT_THROW(lcl::PositionPriorFactor(X(0), Vector3::Zero(), poseNoise()), lcl::InvalidArgument);
  EXPECT_THROW(lcl::BetweenFactor(X(0), X(0), SE3(), poseNoise()), lcl::InvalidArgument);
  EXPECT_THROW(lcl::PositionPriorFactor(X(0), Vector3(NAN, 0, 0), three), lcl::NumericalError);
  try {
    lcl::PriorFactor(X(12), SE3(), three);
  } catch (const lcl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("x12"), std::string::npos) << e.what();
  }
}

TEST(PositionPriorFactorTest, ResidualIsPositionDifference) {
  const lcl::PositionPriorFactor factor(X(0), Vector3(1, 2, 3), NoiseModel::Isotropic(3, 0.5));
  const SE3 T(SO3::Exp(Vector3(0.1, 0.2, 0.3)), Vector3(2, 2, 5));
  EXPECT_TRUE(factor.evaluateError(T).isApprox(Vector3(1, 0, 2)));
  EXPECT_NEAR(factor.error(onePose(T)), 0.5 * 5.0 / 0.25, 1e-12);
  EXPECT_EQ(factor.dim(), 3);
  EXPECT_EQ(factor.measured(), Vector3(1, 2, 3));
}

}  // namespace
