#include "lcl/factors/scr_prior_factor.hpp"

#include "lcl/core/exceptions.hpp"
#include "lcl/core/values.hpp"

namespace lcl {

ScrPriorFactor::ScrPriorFactor(Key key, const SE3& T_world_body, const ScrFit& fit,
                               const ScrCovarianceModel& model, RobustKernelPtr kernel)
    : UnaryFactor(key, model.noiseModel(T_world_body, fit).withKernel(std::move(kernel))),
      T_world_body_(T_world_body),
      inlier_ratio_(fit.inlier_ratio),
      inlier_rmse_(fit.inlier_rmse) {
  if (!isFinite(T_world_body)) {
    throw NumericalError("ScrPriorFactor on " + key.toString() + ": SCR pose is not finite");
  }
}

ScrPriorFactor::Residual ScrPriorFactor::evaluateError(const SE3& T_world_body,
                                                       Jacobian1* J_e_T) const {
  const SE3 E = T_world_body_.between(T_world_body);
  if (!J_e_T) return E.Log();
  Matrix6 Jr_inv;
  const Vector6 e = E.Log(&Jr_inv);
  *J_e_T = Jr_inv;
  return e;
}

void ScrPriorFactor::print(std::ostream& os) const {
  os << "ScrPriorFactor(" << keys()[0] << ", " << T_world_body_ << ", inlier_ratio "
     << inlier_ratio_ << ", inlier_rmse " << inlier_rmse_ << " m)";
}

}  // namespace lcl
