// The five robust kernels: w(d) = rho'(d)/d, rho continuous, rho ≈ d²/2 near 0, w in [0, 1].
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/core/robust_kernel.hpp"

namespace {

using lcl::RobustKernelPtr;

struct KernelCase {
  std::string name;
  double parameter;
};

class RobustKernelTest : public ::testing::TestWithParam<KernelCase> {
 protected:
  RobustKernelPtr kernel() const {
    return lcl::makeRobustKernel(GetParam().name, GetParam().parameter);
  }
  // Whitened norms from 0 to 20 parameters, including the kernel's switch points.
  std::vector<double> samples() const {
    std::vector<double> d;
    const double k = GetParam().parameter;
    for (int i = 1; i <= 400; ++i) d.push_back(0.05 * k * i + 1e-3);
    return d;
  }
};

TEST_P(RobustKernelTest, NameRoundTrips) { EXPECT_EQ(kernel()->name(), GetParam().name); }

TEST_P(RobustKernelTest, WeightIsLossDerivativeOverD) {
  const RobustKernelPtr rho = kernel();
  for (const double d : samples()) {
    const double h = 1e-6 * std::max(1.0, d);
    const double derivative = (rho->loss(d + h) - rho->loss(d - h)) / (2.0 * h);
    EXPECT_NEAR(rho->weight(d), derivative / d, 1e-6) << "d = " << d;
  }
}

TEST_P(RobustKernelTest, LossIsContinuousAndQuadraticNearZero) {
  const RobustKernelPtr rho = kernel();
  EXPECT_EQ(rho->loss(0.0), 0.0);
  for (const double d : {1e-4, 1e-3, 1e-2}) {
    const double scaled = d * GetParam().parameter;
    EXPECT_NEAR(rho->loss(scaled), 0.5 * scaled * scaled, 1e-3 * 0.5 * scaled * scaled);
  }
  EXPECT_NEAR(rho->weight(1e-9), 1.0, 1e-9);
  // To full precision far below the threshold: no cancellation in the formula.
  for (const double d : {1e-9, 1e-7, 1e-5}) {
    const double scaled = d * GetParam().parameter;
    EXPECT_NEAR(rho->loss(scaled) / (0.5 * scaled * scaled), 1.0, 1e-9) << "d = " << scaled;
  }
  // Continuity: no jump larger than the slope allows between neighbouring samples.
  double previous = 0.0;
  for (int i = 1; i <= 20000; ++i) {
    const double d = 1e-3 * GetParam().parameter * i;
    const double step = 1e-3 * GetParam().parameter;
    const double loss = rho->loss(d);
    EXPECT_LE(std::abs(loss - previous), 1.01 * d * step) << "jump at d = " << d;
    EXPECT_GE(loss, previous) << "rho must be non-decreasing, d = " << d;
    previous = loss;
  }
}

TEST_P(RobustKernelTest, WeightInUnitInterval) {
  const RobustKernelPtr rho = kernel();
  for (const double d : samples()) {
    EXPECT_GE(rho->weight(d), 0.0);
    EXPECT_LE(rho->weight(d), 1.0);
    EXPECT_LE(rho->loss(d), 0.5 * d * d + 1e-12);  // never above the Gaussian
  }
  EXPECT_LT(rho->weight(20.0 * GetParam().parameter), 0.1);  // outliers are down-weighted
}

INSTANTIATE_TEST_SUITE_P(AllKernels, RobustKernelTest,
                         ::testing::Values(KernelCase{"huber", 1.345}, KernelCase{"cauchy", 2.3849},
                                           KernelCase{"geman_mcclure", 1.0},
                                           KernelCase{"tukey", 4.6851}, KernelCase{"dcs", 1.0},
                                           KernelCase{"cauchy", 0.5}, KernelCase{"dcs", 10.0}),
                         [](const ::testing::TestParamInfo<KernelCase>& param_info) {
                           return param_info.param.name + "_" + std::to_string(param_info.index);
                         });

TEST(RobustKernelFactoryTest, RejectsUnknownNamesAndBadParameters) {
  EXPECT_THROW(lcl::makeRobustKernel("welsch", 1.0), lcl::InvalidArgument);
  EXPECT_THROW(lcl::makeRobustKernel("Cauchy", 1.0), lcl::InvalidArgument);
  for (const char* name : {"huber", "cauchy", "geman_mcclure", "tukey", "dcs"}) {
    EXPECT_THROW(lcl::makeRobustKernel(name, 0.0), lcl::InvalidArgument) << name;
    EXPECT_THROW(lcl::makeRobustKernel(name, -1.0), lcl::InvalidArgument) << name;
    EXPECT_THROW(lcl::makeRobustKernel(name, NAN), lcl::InvalidArgument) << name;
    EXPECT_THROW(lcl::makeRobustKernel(name, INFINITY), lcl::InvalidArgument) << name;
  }
  try {
    lcl::makeRobustKernel("welsch", 1.0);
  } catch (const lcl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("welsch"), std::string::npos);
  }
}

TEST(RobustKernelValuesTest, KnownValues) {
  EXPECT_NEAR(lcl::HuberKernel(1.0).loss(3.0), 2.5, 1e-12);
  EXPECT_NEAR(lcl::CauchyKernel(1.0).weight(1.0), 0.5, 1e-12);
  EXPECT_NEAR(lcl::GemanMcClureKernel(1.0).loss(1.0), 0.25, 1e-12);
  EXPECT_NEAR(lcl::TukeyKernel(2.0).loss(5.0), 4.0 / 6.0, 1e-12);
  EXPECT_EQ(lcl::TukeyKernel(2.0).weight(2.5), 0.0);
  EXPECT_NEAR(lcl::DcsKernel(1.0).loss(100.0), 1.5 - 2.0 / 10001.0, 1e-12);
  EXPECT_NEAR(lcl::DcsKernel(1.0).weight(3.0), 0.04, 1e-12);  // s = 2/(1+9)
}

}  // namespace
