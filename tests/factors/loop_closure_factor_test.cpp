// LoopClosureFactor: robust by default (Cauchy), error = rho(whitened norm), IRLS linearization.
#include <gtest/gtest.h>

#include <cmath>

#include "lcl/factors/loop_closure_factor.hpp"
#include "lcl/testing/factor_testing.hpp"

namespace {

using lcl::NoiseModel;
using lcl::SE3;
using lcl::SO3;
using lcl::Values;
using lcl::Vector3;
using lcl::Vector6;
using lcl::symbols::X;

NoiseModel closureNoise() {
  Vector6 sigmas;
  sigmas << 0.02, 0.02, 0.05, 0.1, 0.1, 0.3;
  return NoiseModel::Diagonal(sigmas);
}

Values closurePoses() {
  Values values;
  values.insert(X(3), SE3(SO3::Exp(Vector3(0.1, -0.2, 0.4)), Vector3(10.0, 2.0, 0.5)));
  values.insert(X(90), SE3(SO3::Exp(Vector3(-0.1, 0.3, 2.0)), Vector3(12.0, 3.5, 0.2)));
  return values;
}

const SE3 kMeasured(SO3::Exp(Vector3(0.0, 0.1, 1.5)), Vector3(1.0, -1.0, 0.0));

TEST(LoopClosureFactorTest, DefaultKernelIsCauchy) {
  const lcl::LoopClosureFactor factor(X(3), X(90), kMeasured, closureNoise());
  ASSERT_TRUE(factor.noiseModel().isRobust());
  EXPECT_EQ(factor.noiseModel().kernel()->name(), "cauchy");
  EXPECT_EQ(factor.keys(), (lcl::KeyVector{X(3), X(90)}));
  EXPECT_TRUE(factor.measured().isApprox(kMeasured, 0.0));
  const lcl::CauchyKernel expected(lcl::LoopClosureFactor::kDefaultCauchyParameter);
  EXPECT_DOUBLE_EQ(factor.noiseModel().kernel()->weight(3.0), expected.weight(3.0));
}

TEST(LoopClosureFactorTest, AKernelOnTheNoiseModelIsKeptUnlessOneIsGiven) {
  const NoiseModel huber = closureNoise().withKernel(lcl::makeRobustKernel("huber", 1.345));
  EXPECT_EQ(lcl::LoopClosureFactor(X(3), X(90), kMeasured, huber).noiseModel().kernel()->name(),
            "huber");
  const lcl::LoopClosureFactor replaced(X(3), X(90), kMeasured, huber,
                                        lcl::LoopClosureFactor::defaultKernel());
  EXPECT_EQ(replaced.noiseModel().kernel()->name(), "cauchy");
  EXPECT_FALSE(
      lcl::LoopClosureFactor(X(3), X(90), kMeasured, huber, nullptr).noiseModel().isRobust());
}

TEST(LoopClosureFactorTest, ErrorIsKernelLossOfWhitenedNorm) {
  const Values values = closurePoses();
  for (const char* name : {"cauchy", "geman_mcclure", "dcs", "huber", "tukey"}) {
    SCOPED_TRACE(name);
    const lcl::RobustKernelPtr kernel = lcl::makeRobustKernel(name, 2.0);
    const lcl::LoopClosureFactor factor(X(3), X(90), kMeasured, closureNoise(), kernel);
    const Vector6 e = factor.evaluateError(values.at<SE3>(X(3)), values.at<SE3>(X(90)));
    const NoiseModel noise = closureNoise();
    const double d = noise.whiten(e).norm();
    ASSERT_GT(d, 5.0);  // far enough out that the kernel matters
    EXPECT_NEAR(factor.error(values), kernel->loss(d), 1e-12 * (1.0 + kernel->loss(d)));
    EXPECT_LT(factor.error(values), 0.5 * d * d);
  }
}

TEST(LoopClosureFactorTest, NullKernelGivesGaussian) {
  const Values values = closurePoses();
  const lcl::LoopClosureFactor factor(X(3), X(90), kMeasured, closureNoise(), nullptr);
  EXPECT_FALSE(factor.noiseModel().isRobust());
  const Vector6 e = factor.evaluateError(values.at<SE3>(X(3)), values.at<SE3>(X(90)));
  const NoiseModel noise = closureNoise();
  EXPECT_NEAR(factor.error(values), 0.5 * noise.whiten(e).squaredNorm(), 1e-9);
}

TEST(LoopClosureFactorTest, KernelReplacesKernelOfNoiseModel) {
  const NoiseModel noise = closureNoise().withKernel(std::make_shared<lcl::HuberKernel>(1.0));
  const lcl::LoopClosureFactor factor(X(3), X(90), kMeasured, noise,
                                      std::make_shared<lcl::DcsKernel>(1.0));
  EXPECT_EQ(factor.noiseModel().kernel()->name(), "dcs");
}

// linearize scales whitened residual and Jacobians by sqrt(w(d)) (one IRLS step), and the
// resulting gradient J^T r is the exact gradient of the robust cost.
TEST(LoopClosureFactorTest, LinearizeIsIrlsScaledAndGradientExact) {
  const Values values = closurePoses();
  const lcl::LoopClosureFactor factor(X(3), X(90), kMeasured, closureNoise());
  std::vector<lcl::MatrixX> J;
  const lcl::VectorX e = factor.unwhitenedError(values, &J);
  const NoiseModel noise = closureNoise();
  const lcl::MatrixX& R = noise.sqrtInformation();
  const double d = (R * e).norm();
  const double scale = std::sqrt(factor.noiseModel().kernel()->weight(d));
  ASSERT_LT(scale, 0.5);

  lcl::LinearizedFactor out;
  factor.linearize(values, out);
  ASSERT_EQ(out.jacobians.size(), 2u);
  EXPECT_TRUE(out.residual.isApprox(scale * R * e, 1e-12));
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(out.jacobians[k].isApprox(scale * R * J[k], 1e-12));
    const lcl::VectorX gradient = out.jacobians[k].transpose() * out.residual;
    const lcl::Key key = factor.keys()[k];
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6;
      Values plus = values, minus = values;
      plus.update(key, values.at<SE3>(key).retract(h * Vector6::Unit(i)));
      minus.update(key, values.at<SE3>(key).retract(-h * Vector6::Unit(i)));
      const double numeric = (factor.error(plus) - factor.error(minus)) / (2.0 * h);
      EXPECT_NEAR(gradient[i], numeric, 1e-5 * (1.0 + std::abs(numeric))) << key << " axis " << i;
    }
  }
}

TEST(LoopClosureFactorTest, GrossOutlierIsDownWeighted) {
  // A closure 10 sigma off in whitened units gets Cauchy weight 1 / (1 + 100 / k^2).
  const NoiseModel unit = NoiseModel::Isotropic(6, 1.0);
  Vector6 offset = Vector6::Zero();
  offset[3] = 10.0;
  Values values;
  values.insert(X(0), SE3());
  values.insert(X(1), SE3::Exp(offset));
  const lcl::LoopClosureFactor factor(X(0), X(1), SE3(), unit);
  lcl::LinearizedFactor out;
  factor.linearize(values, out);
  const double k = lcl::LoopClosureFactor::kDefaultCauchyParameter;
  EXPECT_NEAR(out.residual.norm(), 10.0 * std::sqrt(1.0 / (1.0 + 100.0 / (k * k))), 1e-9);
}

}  // namespace
