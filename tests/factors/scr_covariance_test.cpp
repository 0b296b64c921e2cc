// SCR covariance models: the formulas, parameter validation, the ScrPriorFactor built on them,
// and the Monte-Carlo consistency of the raw fit-based covariance (mean NEES = 6).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "lcl/core/alignment.hpp"
#include "lcl/factors/scr_covariance.hpp"
#include "lcl/factors/scr_prior_factor.hpp"
#include "lcl/testing/random_poses.hpp"

namespace {

using lcl::Matrix6;
using lcl::ScrFit;
using lcl::SE3;
using lcl::SO3;
using lcl::Vector3;
using lcl::Vector6;

std::vector<Vector3> boxPoints(std::mt19937& rng, int n, double half_extent) {
  std::vector<Vector3> points;
  for (int k = 0; k < n; ++k) points.push_back(lcl::testing::randomVector<3>(rng, half_extent));
  return points;
}

ScrFit fitWithPoints(std::mt19937& rng, int n, double rmse, double ratio) {
  ScrFit fit;
  fit.inlier_points_body = boxPoints(rng, n, 20.0);
  fit.inlier_rmse = rmse;
  fit.inlier_ratio = ratio;
  fit.num_points = static_cast<int>(n / ratio);
  return fit;
}

lcl::FitCovarianceParams rawFit() {
  lcl::FitCovarianceParams params;
  params.sigma_floor_rotation = 0.0;
  params.sigma_floor_translation = 0.0;
  params.correlation_factor = 1.0;
  params.ratio_power = 1.0;
  return params;
}

const SE3 kPose(SO3::Exp(Vector3(0.3, -1.2, 2.0)), Vector3(150.0, -40.0, 3.0));

TEST(FitBasedCovarianceTest, RawFitIsSigmaSquaredTimesInverseNormalMatrix) {
  std::mt19937 rng(1);
  const ScrFit fit = fitWithPoints(rng, 50, 0.3, 1.0);
  // Written out: J_k = [-R [p]x, R], σ² = N rmse² / (3N - 6).
  const lcl::Matrix3 R = kPose.rotation().matrix();
  Matrix6 H = Matrix6::Zero();
  for (const Vector3& p : fit.inlier_points_body) {
    lcl::Matrix36 J;
    J << -R * SO3::hat(p), R;
    H += J.transpose() * J;
  }
  const double sigma2 = 50.0 * 0.09 / (150.0 - 6.0);
  EXPECT_NEAR(lcl::fitResidualVariance(fit), sigma2, 1e-15);
  EXPECT_TRUE(lcl::fitPointInformation(kPose, fit.inlier_points_body).isApprox(H, 1e-12));
  const Matrix6 expected = sigma2 * H.inverse();
  EXPECT_TRUE(lcl::fitBasedCovariance(kPose, fit, rawFit()).isApprox(expected, 1e-9));
}

TEST(FitBasedCovarianceTest, InflationByCorrelationAndRatio) {
  std::mt19937 rng(2);
  ScrFit fit = fitWithPoints(rng, 40, 0.5, 1.0);
  const Matrix6 raw = lcl::fitBasedCovariance(kPose, fit, rawFit());
  fit.inlier_ratio = 0.25;
  lcl::FitCovarianceParams params = rawFit();
  params.correlation_factor = 4.0;
  params.ratio_power = 0.5;
  // max(1, 4) / 0.25^0.5 = 8
  EXPECT_TRUE(lcl::fitBasedCovariance(kPose, fit, params).isApprox(8.0 * raw, 1e-9));
  params.correlation_factor = 0.1;  // below 1 acts as 1
  EXPECT_TRUE(lcl::fitBasedCovariance(kPose, fit, params).isApprox(2.0 * raw, 1e-9));
}

TEST(FitBasedCovarianceTest, FloorsClampSigmasFromBelowOnly) {
  std::mt19937 rng(3);
  ScrFit fit = fitWithPoints(rng, 100, 0.05, 1.0);
  lcl::FitCovarianceParams params = rawFit();
  const Matrix6 raw = lcl::fitBasedCovariance(kPose, fit, params);
  // Floors far above the raw sigmas: the result is the floors themselves.
  params.sigma_floor_rotation = 0.1;
  params.sigma_floor_translation = 2.0;
  Vector6 floors2;
  floors2 << Vector3::Constant(0.01), Vector3::Constant(4.0);
  EXPECT_TRUE(
      lcl::fitBasedCovariance(kPose, fit, params).isApprox(Matrix6(floors2.asDiagonal()), 1e-9));
  // Floors far below: unchanged.
  params.sigma_floor_rotation = 1e-8;
  params.sigma_floor_translation = 1e-8;
  EXPECT_TRUE(lcl::fitBasedCovariance(kPose, fit, params).isApprox(raw, 1e-12));
  // A translation floor only: rotation block untouched, translation block >= floor² I, PD.
  params.sigma_floor_rotation = 0.0;
  params.sigma_floor_translation = 0.5;
  const Matrix6 floored = lcl::fitBasedCovariance(kPose, fit, params);
  const lcl::Matrix3 raw_rotation = raw.topLeftCorner<3, 3>();
  EXPECT_TRUE(raw_rotation.isApprox(floored.topLeftCorner<3, 3>(), 1e-12));
  const Eigen::SelfAdjointEigenSolver<lcl::Matrix3> block(
      lcl::Matrix3(floored.bottomRightCorner<3, 3>()));
  EXPECT_GE(block.eigenvalues().minCoeff(), 0.25 * (1.0 - 1e-9));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6>(floored).eigenvalues().minCoeff(), 0.0);
}

TEST(FitBasedCovarianceTest, BadFitsThrow) {
  std::mt19937 rng(4);
  ScrFit fit = fitWithPoints(rng, 2, 0.1, 1.0);
  EXPECT_THROW(lcl::fitBasedCovariance(kPose, fit, rawFit()), lcl::InvalidArgument);
  fit.inlier_points_body = {Vector3(0, 0, 0), Vector3(1, 1, 1), Vector3(2, 2, 2), Vector3(5, 5, 5)};
  EXPECT_THROW(lcl::fitBasedCovariance(kPose, fit, rawFit()), lcl::NumericalError);  // collinear
  fit = fitWithPoints(rng, 20, 0.0, 1.0);
  EXPECT_THROW(lcl::fitBasedCovariance(kPose, fit, rawFit()), lcl::NumericalError);  // zero
  lcl::FitCovarianceParams params = rawFit();
  params.sigma_floor_rotation = 0.01;
  params.sigma_floor_translation = 0.1;
  // Floors rescue zero RMSE: a zero covariance becomes exactly the floors squared.
  lcl::Vector6 floors_squared;
  floors_squared << 1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2;
  EXPECT_TRUE(lcl::fitBasedCovariance(kPose, fit, params)
                  .isApprox(lcl::Matrix6(floors_squared.asDiagonal()), 1e-9))
      << lcl::fitBasedCovariance(kPose, fit, params);
}

TEST(ScrFitTest, ValidateNamesTheField) {
  const auto throws_naming = [](const ScrFit& fit, const std::string& field) {
    try {
      fit.validate();
    } catch (const lcl::InvalidArgument& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  ScrFit fit;
  EXPECT_NO_THROW(fit.validate());
  fit.inlier_ratio = 0.0;
  EXPECT_TRUE(throws_naming(fit, "inlier_ratio"));
  fit.inlier_ratio = 1.5;
  EXPECT_TRUE(throws_naming(fit, "inlier_ratio"));
  fit.inlier_ratio = NAN;
  EXPECT_TRUE(throws_naming(fit, "inlier_ratio"));
  fit = ScrFit();
  fit.inlier_rmse = -0.1;
  EXPECT_TRUE(throws_naming(fit, "inlier_rmse"));
  fit = ScrFit();
  fit.num_points = -1;
  EXPECT_TRUE(throws_naming(fit, "num_points"));
  fit = ScrFit();
  fit.inlier_points_body = {Vector3(0, NAN, 0)};
  EXPECT_TRUE(throws_naming(fit, "point 0"));
}

TEST(CovarianceParamsTest, ValidateRejectsEachBadParameter) {
  EXPECT_NO_THROW(lcl::FitCovarianceParams().validate());
  EXPECT_NO_THROW(lcl::ScaledCovarianceParams().validate());
  const auto bad_fit = [](auto mutate) {
    lcl::FitCovarianceParams p;
    mutate(p);
    EXPECT_THROW(p.validate(), lcl::InvalidArgument);
    EXPECT_THROW(lcl::ScrCovarianceModel::FitBased(p), lcl::InvalidArgument);
  };
  bad_fit([](auto& p) { p.sigma_floor_rotation = -1.0; });
  bad_fit([](auto& p) { p.sigma_floor_translation = NAN; });
  bad_fit([](auto& p) { p.correlation_factor = INFINITY; });
  bad_fit([](auto& p) { p.ratio_power = -0.5; });
  const auto bad_scaled = [](auto mutate) {
    lcl::ScaledCovarianceParams p;
    mutate(p);
    EXPECT_THROW(p.validate(), lcl::InvalidArgument);
    EXPECT_THROW(lcl::ScrCovarianceModel::ScaledBase(p), lcl::InvalidArgument);
  };
  bad_scaled([](auto& p) { p.base_sigma_rotation = 0.0; });
  bad_scaled([](auto& p) { p.base_sigma_translation = -1.0; });
  bad_scaled([](auto& p) { p.rmse_ref = 0.0; });
  bad_scaled([](auto& p) { p.rmse_power = -1.0; });
  bad_scaled([](auto& p) { p.ratio_power = NAN; });
  bad_scaled([](auto& p) { p.min_scale = 0.0; });
  bad_scaled([](auto& p) { p.max_scale = 0.1; });  // below min_scale 0.25
}

TEST(ScaledBaseCovarianceTest, ScaleFormulaAndClamp) {
  lcl::ScaledCovarianceParams params;
  params.rmse_ref = 0.5;
  params.rmse_power = 2.0;
  params.ratio_power = 1.0;
  params.min_scale = 0.5;
  params.max_scale = 10.0;
  ScrFit fit;
  fit.inlier_rmse = 1.0;
  fit.inlier_ratio = 0.8;
  EXPECT_NEAR(lcl::scaledBaseScale(fit, params), 4.0 / 0.8, 1e-12);
  fit.inlier_rmse = 0.1;  // (0.2)^2 = 0.04 -> clamped to 0.5
  EXPECT_DOUBLE_EQ(lcl::scaledBaseScale(fit, params), 0.5);
  fit.inlier_rmse = 5.0;
  fit.inlier_ratio = 0.1;  // 100 / 0.1 -> clamped to 10
  EXPECT_DOUBLE_EQ(lcl::scaledBaseScale(fit, params), 10.0);
}

TEST(ScaledBaseCovarianceTest, DefaultsAreThePeersSigmas) {
  const lcl::ScaledCovarianceParams params;
  ScrFit fit;
  fit.inlier_rmse = params.rmse_ref;
  fit.inlier_ratio = 1.0;
  const Matrix6 covariance = lcl::scaledBaseCovariance(fit, params);
  const double three_deg = 3.0 * lcl::kPi / 180.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(covariance(i, i)), three_deg, 1e-4);
    EXPECT_NEAR(std::sqrt(covariance(i + 3, i + 3)), 1.0, 1e-12);
  }
  EXPECT_TRUE(covariance.isDiagonal());
  // With the RMSE term off, sigma = base / ratio, the peers' rule (b = 2).
  lcl::ScaledCovarianceParams peers = params;
  peers.rmse_power = 0.0;
  fit.inlier_ratio = 0.5;
  EXPECT_NEAR(std::sqrt(lcl::scaledBaseCovariance(fit, peers)(3, 3)), 2.0, 1e-12);
}

TEST(ScrPriorFactorTest, NoiseModelComesFromTheModel) {
  std::mt19937 rng(5);
  const ScrFit fit = fitWithPoints(rng, 60, 0.4, 0.6);
  const auto fit_model = lcl::ScrCovarianceModel::FitBased();
  const auto scaled_model = lcl::ScrCovarianceModel::ScaledBase();
  EXPECT_EQ(fit_model.kind(), lcl::ScrCovarianceModel::Kind::kFitBased);
  EXPECT_EQ(scaled_model.kind(), lcl::ScrCovarianceModel::Kind::kScaledBase);
  const lcl::ScrPriorFactor a(lcl::symbols::X(1), kPose, fit, fit_model);
  EXPECT_TRUE(a.noiseModel().covariance().isApprox(
      lcl::fitBasedCovariance(kPose, fit, lcl::FitCovarianceParams()), 1e-8));
  const lcl::ScrPriorFactor b(lcl::symbols::X(1), kPose, fit, scaled_model,
                              std::make_shared<lcl::CauchyKernel>(1.0));
  EXPECT_TRUE(b.noiseModel().covariance().isApprox(
      lcl::scaledBaseCovariance(fit, lcl::ScaledCovarianceParams()), 1e-8));
  EXPECT_TRUE(b.noiseModel().isRobust());
  EXPECT_DOUBLE_EQ(b.inlierRatio(), 0.6);
  EXPECT_TRUE(a.evaluateError(kPose).isZero(1e-12));
  ScrFit from_file = fit;
  from_file.inlier_points_body.clear();  // as read from an SCR pose file
  EXPECT_THROW(lcl::ScrPriorFactor(lcl::symbols::X(1), kPose, from_file, fit_model),
               lcl::InvalidArgument);
  const lcl::ScrPriorFactor c(lcl::symbols::X(1), kPose, from_file, scaled_model);
  EXPECT_TRUE(c.noiseModel().covariance().isApprox(
      lcl::scaledBaseCovariance(from_file, lcl::ScaledCovarianceParams()), 1e-8));
}

// Noiseless geometry + Gaussian point noise: T_est from alignRigid, raw fit-based covariance.
// e = Log(T_est^-1 T_true) is the right-perturbation error of the estimate; its NEES e^T Λ e
// must average 6 (chi-square with 6 dof). The left-side error Log(T_true T_est^-1) must not.
TEST(FitBasedCovarianceTest, MonteCarloNeesIsConsistent) {
  constexpr int kTrials = 500;
  constexpr int kPoints = 200;
  constexpr double kNoise = 0.05;  // m
  std::mt19937 rng(20240601);
  std::normal_distribution<double> noise(0.0, kNoise);
  double nees_sum = 0.0, left_nees_sum = 0.0, sigma_sum = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const SE3 T_true = lcl::testing::randomPose(rng, 100.0, 3.0);
    const std::vector<Vector3> p_body = boxPoints(rng, kPoints, 20.0);
    std::vector<Vector3> p_world;
    for (const Vector3& p : p_body)
      p_world.push_back(T_true * p + Vector3(noise(rng), noise(rng), noise(rng)));
    const SE3 T_est = lcl::alignRigid(p_world, p_body);
    double squared = 0.0;
    for (int k = 0; k < kPoints; ++k) squared += (p_world[k] - T_est * p_body[k]).squaredNorm();
    ScrFit fit;
    fit.inlier_points_body = p_body;
    fit.inlier_ratio = 1.0;
    fit.inlier_rmse = std::sqrt(squared / kPoints);
    fit.num_points = kPoints;
    const Matrix6 information = lcl::fitBasedCovariance(T_est, fit, rawFit()).inverse();
    const Vector6 e = T_est.localCoordinates(T_true);
    const Vector6 e_left = (T_true * T_est.inverse()).Log();
    nees_sum += e.dot(information * e);
    left_nees_sum += e_left.dot(information * e_left);
    sigma_sum += std::sqrt(lcl::fitResidualVariance(fit));
  }
  const double mean_nees = nees_sum / kTrials;
  EXPECT_NEAR(mean_nees, 6.0, 0.6);
  EXPECT_GT(left_nees_sum / kTrials, 12.0);
  EXPECT_NEAR(sigma_sum / kTrials, kNoise, 0.02 * kNoise);  // dof-corrected σ is unbiased-ish
  RecordProperty("mean_nees", std::to_string(mean_nees));
  RecordProperty("mean_nees_left_side", std::to_string(left_nees_sum / kTrials));
  std::cout << "[ mean NEES ] right side " << mean_nees << " (left side " << left_nees_sum / kTrials
            << ") over " << kTrials << " trials\n";
}

}  // namespace
