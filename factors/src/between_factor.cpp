#include "lcl/factors/between_factor.hpp"

#include "lcl/core/exceptions.hpp"
#include "lcl/core/values.hpp"

namespace lcl {

BetweenFactor::BetweenFactor(Key key_i, Key key_j, const SE3& T_i_j, NoiseModel noise_model)
    : BinaryFactor(key_i, key_j, std::move(noise_model)), T_i_j_(T_i_j) {
  if (!isFinite(T_i_j)) {
    throw NumericalError("BetweenFactor(" + key_i.toString() + ", " + key_j.toString() +
                         "): measurement is not finite");
  }
}

BetweenFactor::Residual BetweenFactor::evaluateError(const SE3& T_world_i, const SE3& T_world_j,
                                                     Jacobian1* J_e_Ti, Jacobian2* J_e_Tj) const {
  const SE3 T_i_j = T_world_i.between(T_world_j);
  const SE3 E = T_i_j_.between(T_i_j);
  if (!J_e_Ti && !J_e_Tj) return E.Log();
  Matrix6 Jr_inv;
  const Vector6 e = E.Log(&Jr_inv);
  if (J_e_Ti) *J_e_Ti = -Jr_inv * T_i_j.inverse().Adjoint();
  if (J_e_Tj) *J_e_Tj = Jr_inv;
  return e;
}

void BetweenFactor::print(std::ostream& os) const {
  os << "BetweenFactor(" << keys()[0] << ", " << keys()[1] << ", " << T_i_j_ << ")";
}

}  // namespace lcl
