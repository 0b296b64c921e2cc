#include "lcl/factors/scr_covariance.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

void require(bool ok, const char* where, const char* name, double value, const char* range) {
  if (ok) return;
  throw InvalidArgument(std::string(where) + ": " + name + " must be " + range + ", got " +
                        numberForMessage(value));
}

bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

// Raises Σ so that, in the axes whose floor is > 0 and in units of those floors, no direction
// has a variance below 1: Σ_cc/(f f^T) = V diag(s) V^T becomes V diag(max(s, 1)) V^T. Only a
// positive semi-definite term is added, so Σ stays positive definite.
Matrix6 applySigmaFloors(const Matrix6& covariance, double floor_rotation,
                         double floor_translation) {
  Vector6 floors;
  floors << Vector3::Constant(floor_rotation), Vector3::Constant(floor_translation);
  std::vector<int> axes;
  for (int i = 0; i < 6; ++i) {
    if (floors[i] > 0.0) axes.push_back(i);
  }
  if (axes.empty()) return covariance;
  const int m = static_cast<int>(axes.size());
  MatrixX normalized(m, m);
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) {
      normalized(r, c) = covariance(axes[r], axes[c]) / (floors[axes[r]] * floors[axes[c]]);
    }
  }
  const Eigen::SelfAdjointEigenSolver<MatrixX> eig(normalized);
  const VectorX raise = (1.0 - eig.eigenvalues().array()).max(0.0).matrix();
  const MatrixX added = eig.eigenvectors() * raise.asDiagonal() * eig.eigenvectors().transpose();
  Matrix6 floored = covariance;
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) {
      floored(axes[r], axes[c]) += added(r, c) * floors[axes[r]] * floors[axes[c]];
    }
  }
  return 0.5 * (floored + floored.transpose());
}

void requirePositiveDefinite(const Matrix6& covariance, const char* what) {
  if (!covariance.allFinite() || Eigen::LLT<Matrix6>(covariance).info() != Eigen::Success) {
    throw NumericalError(std::string(what) +
                         ": covariance is not positive definite (zero inlier RMSE with zero "
                         "sigma floors?)");
  }
}

}  // namespace

void ScrFit::validate() const {
  require(std::isfinite(inlier_ratio) && inlier_ratio > 0.0 && inlier_ratio <= 1.0, "ScrFit",
          "inlier_ratio", inlier_ratio, "in (0, 1]");
  require(nonNegative(inlier_rmse), "ScrFit", "inlier_rmse", inlier_rmse, "finite and >= 0");
  require(num_points >= 0, "ScrFit", "num_points", num_points, ">= 0");
  for (std::size_t k = 0; k < inlier_points_body.size(); ++k) {
    if (!inlier_points_body[k].allFinite()) {
      throw InvalidArgument("ScrFit: inlier point " + std::to_string(k) + " is not finite");
    }
  }
}

void FitCovarianceParams::validate() const {
  const char* where = "FitCovarianceParams";
  require(nonNegative(sigma_floor_rotation), where, "sigma_floor_rotation", sigma_floor_rotation,
          "finite and >= 0");
  require(nonNegative(sigma_floor_translation), where, "sigma_floor_translation",
          sigma_floor_translation, "finite and >= 0");
  require(std::isfinite(correlation_factor), where, "correlation_factor", correlation_factor,
          "finite");
  require(nonNegative(ratio_power), where, "ratio_power", ratio_power, "finite and >= 0");
}

void ScaledCovarianceParams::validate() const {
  const char* where = "ScaledCovarianceParams";
  require(positive(base_sigma_rotation), where, "base_sigma_rotation", base_sigma_rotation,
          "finite and > 0");
  require(positive(base_sigma_translation), where, "base_sigma_translation", base_sigma_translation,
          "finite and > 0");
  require(positive(rmse_ref), where, "rmse_ref", rmse_ref, "finite and > 0");
  require(nonNegative(rmse_power), where, "rmse_power", rmse_power, "finite and >= 0");
  require(nonNegative(ratio_power), where, "ratio_power", ratio_power, "finite and >= 0");
  require(positive(min_scale), where, "min_scale", min_scale, "finite and > 0");
  require(positive(max_scale), where, "max_scale", max_scale, "finite and > 0");
  if (min_scale > max_scale) {
    throw InvalidArgument(std::string(where) + ": min_scale must be <= max_scale, got min_scale " +
                          numberForMessage(min_scale) + " and max_scale " +
                          numberForMessage(max_scale));
  }
}

Matrix6 fitPointInformation(const SE3& T_world_body, const std::vector<Vector3>& points_body) {
  if (points_body.size() < 3) {
    throw InvalidArgument("fit-based SCR covariance needs >= 3 inlier points, got " +
                          std::to_string(points_body.size()) +
                          " (a fit read from a file has none: use the scaled-base model)");
  }
  Matrix6 H = Matrix6::Zero();
  Matrix36 J;
  for (const Vector3& p_body : points_body) {
    T_world_body.act(p_body, &J);
    H.noalias() += J.transpose() * J;
  }
  return H;
}

double fitResidualVariance(const ScrFit& fit) {
  const double n = static_cast<double>(fit.inlier_points_body.size());
  if (n < 3) {
    throw InvalidArgument("fitResidualVariance: needs >= 3 inlier points, got " +
                          std::to_string(fit.inlier_points_body.size()));
  }
  return n * fit.inlier_rmse * fit.inlier_rmse / (3.0 * n - 6.0);
}

Matrix6 fitBasedCovariance(const SE3& T_world_body, const ScrFit& fit,
                           const FitCovarianceParams& params) {
  fit.validate();
  params.validate();
  const Matrix6 H = fitPointInformation(T_world_body, fit.inlier_points_body);
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(H);
  if (!(eig.eigenvalues()[0] > 1e-12 * eig.eigenvalues()[5])) {
    throw NumericalError("fit-based SCR covariance: the " +
                         std::to_string(fit.inlier_points_body.size()) +
                         " inlier points are collinear, the pose is not determined");
  }
  const Matrix6 H_inv = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                        eig.eigenvectors().transpose();
  const double inflation =
      std::max(1.0, params.correlation_factor) / std::pow(fit.inlier_ratio, params.ratio_power);
  const Matrix6 covariance =
      applySigmaFloors(inflation * fitResidualVariance(fit) * H_inv, params.sigma_floor_rotation,
                       params.sigma_floor_translation);
  requirePositiveDefinite(covariance, "fit-based SCR covariance");
  return covariance;
}

double scaledBaseScale(const ScrFit& fit, const ScaledCovarianceParams& params) {
  fit.validate();
  params.validate();
  const double s = std::pow(fit.inlier_rmse / params.rmse_ref, params.rmse_power) /
                   std::pow(fit.inlier_ratio, params.ratio_power);
  return std::clamp(s, params.min_scale, params.max_scale);
}

Matrix6 scaledBaseCovariance(const ScrFit& fit, const ScaledCovarianceParams& params) {
  Vector6 variances;
  variances << Vector3::Constant(params.base_sigma_rotation * params.base_sigma_rotation),
      Vector3::Constant(params.base_sigma_translation * params.base_sigma_translation);
  return scaledBaseScale(fit, params) * Matrix6(variances.asDiagonal());
}

ScrCovarianceModel ScrCovarianceModel::FitBased(const FitCovarianceParams& params) {
  params.validate();
  ScrCovarianceModel model(Kind::kFitBased);
  model.fit_params_ = params;
  return model;
}

ScrCovarianceModel ScrCovarianceModel::ScaledBase(const ScaledCovarianceParams& params) {
  params.validate();
  ScrCovarianceModel model(Kind::kScaledBase);
  model.scaled_params_ = params;
  return model;
}

Matrix6 ScrCovarianceModel::covariance(const SE3& T_world_body, const ScrFit& fit) const {
  if (kind_ == Kind::kFitBased) return fitBasedCovariance(T_world_body, fit, fit_params_);
  return scaledBaseCovariance(fit, scaled_params_);
}

NoiseModel ScrCovarianceModel::noiseModel(const SE3& T_world_body, const ScrFit& fit) const {
  return NoiseModel::FromCovariance(covariance(T_world_body, fit));
}

}  // namespace lcl
