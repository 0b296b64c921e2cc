#pragma once
/// @file scr_prior_factor.hpp
/// Absolute pose prior from a scene-coordinate-regression (SCR) localizer. Same residual and
/// exact Jacobian as PriorFactor (docs/math/factors.md, eq. prior):
///   e = Log(T_world_body_meas^-1 * T_world_body),   J_e_T = Jr^-1(e)
/// but its covariance comes from the SCR fit through a ScrCovarianceModel
/// (scr_covariance.hpp, docs/math/scr_covariance.md), computed once at construction at the
/// measured pose. An optional robust kernel guards against confident wrong SCR poses.

#include "lcl/core/factor.hpp"
#include "lcl/factors/scr_covariance.hpp"

namespace lcl {

class ScrPriorFactor final : public UnaryFactor<6, SE3> {
 public:
  /// `T_world_body`: the SCR pose. Throws InvalidArgument for an invalid fit or a fit-based
  /// model without inlier points, NumericalError for a degenerate fit (scr_covariance.hpp).
  ScrPriorFactor(Key key, const SE3& T_world_body, const ScrFit& fit,
                 const ScrCovarianceModel& model, RobustKernelPtr kernel = nullptr);

  Residual evaluateError(const SE3& T_world_body, Jacobian1* J_e_T = nullptr) const override;

  const SE3& measured() const { return T_world_body_; }
  /// The fit's inlier ratio and RMSE (m), kept for diagnostics.
  double inlierRatio() const { return inlier_ratio_; }
  double inlierRmse() const { return inlier_rmse_; }
  void print(std::ostream& os) const override;

 private:
  SE3 T_world_body_;
  double inlier_ratio_;
  double inlier_rmse_;
};

}  // namespace lcl
