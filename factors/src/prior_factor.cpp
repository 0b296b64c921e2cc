#include "lcl/factors/prior_factor.hpp"

#include "lcl/core/exceptions.hpp"
#include "lcl/core/values.hpp"

namespace lcl {

PriorFactor::PriorFactor(Key key, const SE3& T_world_body, NoiseModel noise_model)
    : UnaryFactor(key, std::move(noise_model)), T_world_body_(T_world_body) {
  if (!isFinite(T_world_body)) {
    throw NumericalError("PriorFactor on " + key.toString() + ": prior pose is not finite");
  }
}

PriorFactor::Residual PriorFactor::evaluateError(const SE3& T_world_body, Jacobian1* J_e_T) const {
  const SE3 E = T_world_body_.between(T_world_body);
  if (!J_e_T) return E.Log();
  Matrix6 Jr_inv;
  const Vector6 e = E.Log(&Jr_inv);
  *J_e_T = Jr_inv;
  return e;
}

void PriorFactor::print(std::ostream& os) const {
  os << "PriorFactor(" << keys()[0] << ", " << T_world_body_ << ")";
}

}  // namespace lcl
