#pragma once
/// @file scr_covariance.hpp
/// Covariance of an SCR pose `T_world_body` from the statistics of its fit (RANSAC + Kabsch on
/// predicted scene coordinates), over the [omega; v] right-perturbation tangent: the pose is
/// modelled as `T_true = T_world_body * Exp(delta)`, `delta ~ N(0, Σ)`. Two models
/// (formulas and reasoning in docs/math/scr_covariance.md):
///
/// - fit-based: `Σ_raw = σ² (Σ_k J_kᵀ J_k)^-1` over the inlier body points p_k, with
///   `J_k = d(R p_k + t)/dxi = [-R [p_k]x, R]` and `σ² = N rmse² / (3N - 6)` the per-coordinate
///   residual variance; then `Σ = Σ_raw · max(1, correlation_factor) / inlier_ratio^ratio_power`,
///   and its eigenvalues clamped so that no direction (in units of the floors) has a sigma below
///   the rotation / translation floors. SCR errors are correlated across points, so Σ_raw is
///   over-confident; the inflation and floors say by how much.
/// - scaled-base: `Σ = s · Σ_0`, `s = clamp((inlier_rmse / rmse_ref)^a / inlier_ratio^b,
///   s_min, s_max)`, for fits known only by their summary (the SCR pose files).

#include <vector>

#include "lcl/core/noise_model.hpp"
#include "lcl/core/se3.hpp"

namespace lcl {

/// What an SCR fit reports. Files carry only the three scalars; the points are optional.
struct ScrFit {
  /// Inlier points in the body frame (m); needed by the fit-based model only.
  std::vector<Vector3> inlier_points_body;
  /// Inliers / correspondences, in (0, 1].
  double inlier_ratio = 1.0;
  /// Root mean square over inliers of the 3D residual norm ||p_world_k - T p_body_k|| (m).
  double inlier_rmse = 0.0;
  /// Number of correspondences the fit ran on (inliers = inlier_ratio * num_points).
  int num_points = 0;

  /// Throws InvalidArgument naming the field and value if out of range or not finite.
  void validate() const;
};

/// Parameters of the fit-based model. Floors 0, correlation_factor 1 and a fit with
/// inlier_ratio 1 give the raw least-squares covariance.
struct FitCovarianceParams {
  double sigma_floor_rotation = 0.00873;  ///< rad (0.5 deg), >= 0
  double sigma_floor_translation = 0.1;   ///< m, >= 0
  /// Variance inflation for errors shared by neighbouring points (about N / N_effective);
  /// values below 1 act as 1.
  double correlation_factor = 25.0;
  double ratio_power = 1.0;  ///< exponent of inlier_ratio in the inflation, >= 0

  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

/// Parameters of the scaled-base model. Σ_0 = diag(rot², rot², rot², tr², tr², tr²) with the
/// sigmas of the GTSAM peers' setup (1.0 m, 3 deg).
struct ScaledCovarianceParams {
  double base_sigma_rotation = 0.05236;  ///< rad (3 deg), > 0
  double base_sigma_translation = 1.0;   ///< m, > 0
  double rmse_ref = 0.6;                 ///< m, > 0: the inlier RMSE at which s = 1 (ratio 1)
  double rmse_power = 2.0;               ///< a >= 0 (2: sigma proportional to RMSE)
  double ratio_power = 2.0;              ///< b >= 0 (2: sigma divided by the ratio, as the peers)
  double min_scale = 0.25;               ///< s_min > 0
  double max_scale = 100.0;              ///< s_max >= s_min

  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

/// `Σ_k J_kᵀ J_k` over the fit's inlier points at `T_world_body` (unit point variance).
/// Throws InvalidArgument with fewer than 3 points.
Matrix6 fitPointInformation(const SE3& T_world_body, const std::vector<Vector3>& points_body);

/// `σ² = N rmse² / (3N - 6)` (m²), N = number of inlier points; throws InvalidArgument if N < 3.
double fitResidualVariance(const ScrFit& fit);

/// The fit-based covariance (see the file comment). Throws InvalidArgument for a fit without
/// >= 3 inlier points or invalid params, NumericalError if the points are collinear or the
/// result is not positive definite (zero RMSE with zero floors).
Matrix6 fitBasedCovariance(const SE3& T_world_body, const ScrFit& fit,
                           const FitCovarianceParams& params);

/// The clamped scale s of the scaled-base model.
double scaledBaseScale(const ScrFit& fit, const ScaledCovarianceParams& params);
/// `s · Σ_0`.
Matrix6 scaledBaseCovariance(const ScrFit& fit, const ScaledCovarianceParams& params);

/// One of the two models, chosen at configuration time.
class ScrCovarianceModel {
 public:
  enum class Kind { kFitBased, kScaledBase };

  /// Validates `params` (throws InvalidArgument).
  static ScrCovarianceModel FitBased(const FitCovarianceParams& params = FitCovarianceParams());
  static ScrCovarianceModel ScaledBase(
      const ScaledCovarianceParams& params = ScaledCovarianceParams());

  Kind kind() const { return kind_; }
  /// Covariance of `T_world_body` over [omega; v] (rad², m²).
  Matrix6 covariance(const SE3& T_world_body, const ScrFit& fit) const;
  /// The Gaussian noise model of that covariance.
  NoiseModel noiseModel(const SE3& T_world_body, const ScrFit& fit) const;

 private:
  explicit ScrCovarianceModel(Kind kind) : kind_(kind) {}

  Kind kind_;
  FitCovarianceParams fit_params_;
  ScaledCovarianceParams scaled_params_;
};

}  // namespace lcl
