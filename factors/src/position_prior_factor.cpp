#include "lcl/factors/position_prior_factor.hpp"

#include "lcl/core/exceptions.hpp"

namespace lcl {

PositionPriorFactor::PositionPriorFactor(Key key, const Vector3& p_world, NoiseModel noise_model)
    : UnaryFactor(key, std::move(noise_model)), p_world_(p_world) {
  if (!p_world_.allFinite()) {
    throw NumericalError("PositionPriorFactor on " + key.toString() + ": position is not finite");
  }
}

PositionPriorFactor::Residual PositionPriorFactor::evaluateError(const SE3& T_world_body,
                                                                 Jacobian1* J_e_T) const {
  if (J_e_T) {
    J_e_T->leftCols<3>().setZero();
    J_e_T->rightCols<3>() = T_world_body.rotation().matrix();
  }
  return T_world_body.translation() - p_world_;
}

void PositionPriorFactor::print(std::ostream& os) const {
  os << "PositionPriorFactor(" << keys()[0] << ", p_world=[" << p_world_.x() << ", " << p_world_.y()
     << ", " << p_world_.z() << "])";
}

}  // namespace lcl
