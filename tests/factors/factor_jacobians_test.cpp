// Every factor's analytic Jacobians against central differences through retract: at the hard
// poses (identity, 1e-8 rad, both sides of the 1e-2 rad series switch, near pi, 100 m / > 1
// rad), with residuals near pi, and at 150 seeded random points with large residuals; and its
// linearize() (whitening with a full covariance, each robust kernel, the loss gradient).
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
  for (const auto& hard : residualPoses()) {  // residual = Log(hard.T)
    SCOPED_TRACE(hard.name);
    const SE3 T_world_i = lcl::testing::randomPose(rng, 50.0, 3.0);
    const SE3 T_i_j = lcl::testing::randomPose(rng, 20.0, 3.0);
    const lcl::LoopClosureFactor factor(X(0), X(1), T_i_j, poseNoise());
    EXPECT_TRUE(jacobiansNear(factor, twoPoses(T_world_i, T_world_i * T_i_j * hard.T)));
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

// A random full (correlated) covariance over n axes, sigmas 0.05 .. 0.5.
NoiseModel correlatedNoise(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> entry(-0.2, 0.2);
  lcl::MatrixX A(n, n);
  for (int k = 0; k < n * n; ++k) A.data()[k] = entry(rng);
  A += 0.1 * lcl::MatrixX::Identity(n, n);
  return NoiseModel::FromCovariance(A * A.transpose() + 0.0025 * lcl::MatrixX::Identity(n, n));
}

// What the optimizers see, linearize(): whitened with a full covariance, weighted by each
// kernel (parameters 0.5 and 5 so that residuals fall on both sides of each kernel's knee),
// and J^T r equal to the loss gradient, for every factor at the hard poses and random points.
TEST(FactorJacobiansTest, LinearizationWithFullCovarianceAndEachKernel) {
  std::mt19937 rng(11);
  std::vector<lcl::RobustKernelPtr> kernels = {nullptr};
  for (const char* name : {"huber", "cauchy", "geman_mcclure", "tukey", "dcs"}) {
    for (const double parameter : {0.5, 5.0})
      kernels.push_back(lcl::makeRobustKernel(name, parameter));
  }
  lcl::ScrFit fit;
  fit.inlier_ratio = 0.4;
  fit.inlier_rmse = 0.9;
  fit.num_points = 500;
  const auto scr_model = lcl::ScrCovarianceModel::ScaledBase();
  std::vector<PosePair> pairs = posePairs();
  pairs.resize(pairs.size() - kRandomTrials + 30);  // the hard pairs and 30 random ones
  int checked = 0;
  for (const PosePair& pair : pairs) {
    for (const lcl::RobustKernelPtr& kernel : kernels) {
      SCOPED_TRACE(pair.name + " kernel " + (kernel ? kernel->name() : std::string("none")));
      const NoiseModel pose_noise = correlatedNoise(rng, 6).withKernel(kernel);
      const NoiseModel position_noise = correlatedNoise(rng, 3).withKernel(kernel);
      const SE3 T_i_j = lcl::testing::randomPose(rng, 20.0, 3.0);
      const Values one = onePose(pair.b);
      const Values two = twoPoses(pair.a, pair.b);
      const lcl::PriorFactor prior(X(0), pair.a, pose_noise);
      const lcl::PositionPriorFactor position(X(0), pair.a.translation(), position_noise);
      const lcl::ScrPriorFactor scr(X(0), pair.a, fit, scr_model, kernel);
      const lcl::BetweenFactor between(X(0), X(1), T_i_j, pose_noise);
      const lcl::LoopClosureFactor loop(X(0), X(1), T_i_j, pose_noise.withKernel(nullptr), kernel);
      EXPECT_TRUE(lcl::testing::factorLinearizationNear(prior, one, kTol, stepFor(prior, one)));
      EXPECT_TRUE(lcl::testing::factorLinearizationNear(position, one, kTol));
      EXPECT_TRUE(lcl::testing::factorLinearizationNear(scr, one, kTol, stepFor(scr, one)));
      EXPECT_TRUE(lcl::testing::factorLinearizationNear(between, two, kTol, stepFor(between, two)));
      EXPECT_TRUE(lcl::testing::factorLinearizationNear(loop, two, kTol, stepFor(loop, two)));
      checked += 5;
    }
  }
  EXPECT_GT(checked, 1000);
}

// The linearization check must catch whitening in the wrong order (J R instead of R J), which
// factorJacobiansNear (unwhitened) cannot see.
class TransposedWhiteningPrior final : public lcl::UnaryFactor<6, SE3> {
 public:
  explicit TransposedWhiteningPrior(NoiseModel noise) : UnaryFactor(X(0), std::move(noise)) {}
  Residual evaluateError(const SE3& T, Jacobian1* J) const override {
    const Vector6 r = T.Log();
    if (J) *J = SE3::rightJacobianInverse(r);
    return r;
  }
  void linearize(const Values& values, lcl::LinearizedFactor& out) const override {
    Jacobian1 J;
    const Residual r = evaluateError(values.at<SE3>(X(0)), &J);
    out.residual = noiseModel().whiten(r);
    out.jacobians = {J * noiseModel().sqrtInformation()};
  }
};

TEST(FactorJacobiansTest, LinearizationCheckerRejectsWhiteningInTheWrongOrder) {
  std::mt19937 rng(3);
  const TransposedWhiteningPrior factor(correlatedNoise(rng, 6));
  const Values values = onePose(SE3(SO3::Exp(Vector3(0.4, -0.3, 0.8)), Vector3(3.0, 1.0, -2.0)));
  EXPECT_TRUE(lcl::testing::factorJacobiansNear(factor, values, kTol));
  const ::testing::AssertionResult result =
      lcl::testing::factorLinearizationNear(factor, values, kTol);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("whitened Jacobian"), std::string::npos)
      << result.message();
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

TEST(FactorNoiseTest, ANonFiniteMeasurementThrowsAtConstruction) {
  const SE3 bad(lcl::SO3(), Vector3(NAN, 0, 0));
  EXPECT_THROW(lcl::PriorFactor(X(0), bad, poseNoise()), lcl::NumericalError);
  EXPECT_THROW(lcl::BetweenFactor(X(0), X(1), bad, poseNoise()), lcl::NumericalError);
  EXPECT_THROW(lcl::LoopClosureFactor(X(0), X(1), bad, poseNoise()), lcl::NumericalError);
  lcl::ScrFit fit;
  fit.inlier_ratio = 0.5;
  EXPECT_THROW(lcl::ScrPriorFactor(X(0), bad, fit, lcl::ScrCovarianceModel::ScaledBase()),
               lcl::NumericalError);
  try {
    lcl::BetweenFactor(X(3), X(4), bad, poseNoise());
  } catch (const lcl::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("BetweenFactor(x3, x4): measurement is not finite"),
              std::string::npos)
        << e.what();
  }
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
