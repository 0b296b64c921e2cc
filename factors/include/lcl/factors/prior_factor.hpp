#pragma once
/// @file prior_factor.hpp
/// Absolute pose prior. Residual (docs/math/factors.md, eq. prior):
///   e = Log(T_world_body_meas^-1 * T_world_body),   J_e_T = Jr^-1(e)
/// exact at any residual (GTSAM's PriorFactor uses J = I, right only at e = 0).

#include "lcl/core/factor.hpp"

namespace lcl {

class PriorFactor final : public UnaryFactor<6, SE3> {
 public:
  PriorFactor(Key key, const SE3& T_world_body, NoiseModel noise_model);

  Residual evaluateError(const SE3& T_world_body, Jacobian1* J_e_T = nullptr) const override;

  const SE3& measured() const { return T_world_body_; }
  void print(std::ostream& os) const override;

 private:
  SE3 T_world_body_;
};

}  // namespace lcl
