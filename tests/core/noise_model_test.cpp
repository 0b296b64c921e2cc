// NoiseModel constructors agree with each other; whitening; typed errors for bad inputs.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "lcl/core/exceptions.hpp"
#include "lcl/core/noise_model.hpp"

namespace {

using lcl::MatrixX;
using lcl::NoiseModel;
using lcl::VectorX;

// A random symmetric positive definite 6x6 covariance with a spread of scales.
MatrixX randomCovariance(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixX A(6, 6);
  for (int i = 0; i < 36; ++i) A(i) = normal(rng);
  VectorX scales(6);
  scales << 0.01, 0.02, 0.05, 0.5, 1.0, 2.0;
  return scales.asDiagonal() * (A * A.transpose() + 0.5 * MatrixX::Identity(6, 6)) *
         scales.asDiagonal();
}

TEST(NoiseModelTest, CovarianceInformationAndSqrtInformationAgree) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const MatrixX covariance = randomCovariance(rng);
    const MatrixX information = covariance.inverse();
    const NoiseModel from_cov = NoiseModel::FromCovariance(covariance);
    const NoiseModel from_info = NoiseModel::FromInformation(information);
    const NoiseModel from_sqrt = NoiseModel::FromSqrtInformation(from_info.sqrtInformation());
    EXPECT_TRUE(from_cov.information().isApprox(information, 1e-8));
    EXPECT_TRUE(from_info.covariance().isApprox(covariance, 1e-8));
    EXPECT_TRUE(from_sqrt.information().isApprox(information, 1e-8));
    // R is upper triangular with R^T R = Σ^-1.
    const MatrixX& R = from_cov.sqrtInformation();
    EXPECT_TRUE(R.isUpperTriangular(1e-12));
    const VectorX r = VectorX::LinSpaced(6, -1.0, 2.0);
    EXPECT_NEAR(from_cov.whiten(r).squaredNorm(), r.dot(information * r),
                1e-8 * r.dot(information * r));
    EXPECT_NEAR(from_cov.loss(r), 0.5 * r.dot(information * r), 1e-8 * r.dot(information * r));
  }
}

TEST(NoiseModelTest, DiagonalAndIsotropicAgreeWithCovariance) {
  VectorX sigmas(3);
  sigmas << 0.1, 2.0, 0.5;
  const NoiseModel diagonal = NoiseModel::Diagonal(sigmas);
  const MatrixX covariance = sigmas.cwiseAbs2().asDiagonal();
  EXPECT_TRUE(diagonal.covariance().isApprox(covariance, 1e-12));
  EXPECT_TRUE(
      NoiseModel::FromCovariance(covariance).information().isApprox(diagonal.information(), 1e-12));
  const NoiseModel isotropic = NoiseModel::Isotropic(4, 0.25);
  EXPECT_EQ(isotropic.dim(), 4);
  EXPECT_TRUE(isotropic.covariance().isApprox(0.0625 * MatrixX::Identity(4, 4), 1e-12));
  EXPECT_TRUE(isotropic.whiten(VectorX::Ones(4)).isApprox(4.0 * VectorX::Ones(4)));
  EXPECT_FALSE(isotropic.isRobust());
  EXPECT_DOUBLE_EQ(isotropic.robustScale(10.0), 1.0);
}

TEST(NoiseModelTest, BadCovariancesThrowNumericalError) {
  MatrixX non_symmetric = MatrixX::Identity(3, 3);
  non_symmetric(0, 1) = 0.5;
  EXPECT_THROW(NoiseModel::FromCovariance(non_symmetric), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromInformation(non_symmetric), lcl::NumericalError);
  MatrixX indefinite = MatrixX::Identity(3, 3);
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(NoiseModel::FromCovariance(indefinite), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromInformation(indefinite), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromCovariance(MatrixX::Zero(3, 3)), lcl::NumericalError);
  MatrixX with_nan = MatrixX::Identity(3, 3);
  with_nan(1, 1) = NAN;
  EXPECT_THROW(NoiseModel::FromCovariance(with_nan), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromInformation(with_nan), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromSqrtInformation(with_nan), lcl::NumericalError);
  EXPECT_THROW(NoiseModel::FromSqrtInformation(MatrixX::Zero(3, 3)), lcl::NumericalError);
  // Singular by its condition, whatever its scale or determinant.
  MatrixX nearly_singular(2, 2);
  nearly_singular << 1, 1, 1, 1 + 1e-15;
  EXPECT_THROW(NoiseModel::FromSqrtInformation(nearly_singular), lcl::NumericalError);
  // Tiny but well conditioned, and not triangular: kept as given, R^T R the information.
  const NoiseModel tiny = NoiseModel::FromSqrtInformation(1e-60 * MatrixX::Identity(3, 3));
  EXPECT_TRUE(tiny.information().isApprox(1e-120 * MatrixX::Identity(3, 3)));
  MatrixX swap(2, 2);
  swap << 0, 2, 3, 0;
  const NoiseModel swapped = NoiseModel::FromSqrtInformation(swap);
  EXPECT_TRUE(swapped.information().isApprox(swap.transpose() * swap));
  const VectorX r = (VectorX(2) << 0.5, -1.5).finished();
  EXPECT_NEAR(swapped.whiten(r).norm(), (swap * r).norm(), 1e-12);
  EXPECT_NEAR(swapped.loss(r), 0.5 * (swap * r).squaredNorm(), 1e-12);
  EXPECT_THROW(NoiseModel::FromCovariance(MatrixX::Identity(3, 2)), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::FromCovariance(MatrixX()), lcl::InvalidArgument);
}

TEST(NoiseModelTest, BadSigmasThrowInvalidArgument) {
  EXPECT_THROW(NoiseModel::Diagonal(VectorX::Zero(3)), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Diagonal(VectorX::Constant(3, -1.0)), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Diagonal(VectorX::Constant(3, NAN)), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Diagonal(VectorX::Constant(3, INFINITY)), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Diagonal(VectorX()), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Isotropic(0, 1.0), lcl::InvalidArgument);
  EXPECT_THROW(NoiseModel::Isotropic(3, 0.0), lcl::InvalidArgument);
  try {
    NoiseModel::Isotropic(3, -1e-9);
    FAIL() << "expected InvalidArgument";
  } catch (const lcl::InvalidArgument& e) {
    // Its own name, and the value as given (not -0.000000).
    EXPECT_NE(std::string(e.what()).find("Isotropic: sigma must be finite and > 0, got -1e-09"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(NoiseModel::Isotropic(3, 1.0).loss(VectorX::Zero(2)), lcl::InvalidArgument);
}

TEST(NoiseModelTest, KernelChangesLossAndScaleOnly) {
  const NoiseModel gaussian = NoiseModel::Isotropic(3, 0.5);
  const NoiseModel robust = gaussian.withKernel(std::make_shared<lcl::CauchyKernel>(1.0));
  EXPECT_TRUE(robust.isRobust());
  EXPECT_EQ(robust.kernel()->name(), "cauchy");
  EXPECT_TRUE(robust.sqrtInformation().isApprox(gaussian.sqrtInformation()));
  const VectorX r = VectorX::Constant(3, 1.0);  // whitened norm 2 sqrt(3)
  const double d = 2.0 * std::sqrt(3.0);
  EXPECT_NEAR(robust.loss(r), 0.5 * std::log1p(d * d), 1e-12);
  EXPECT_NEAR(robust.robustScale(d), std::sqrt(1.0 / (1.0 + d * d)), 1e-12);
  EXPECT_FALSE(robust.withKernel(nullptr).isRobust());
}

}  // namespace
