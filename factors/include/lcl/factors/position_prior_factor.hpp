#pragma once
/// @file position_prior_factor.hpp
/// Prior on the position of a pose only, e.g. a GNSS fix or the translation of an SCR pose
/// whose rotation is not trusted. Residual (docs/math/factors.md, eq. position-prior):
///   e = t(T_world_body) - p_world   (m, in the world frame)
///   J_e_T = [0_3x3, R_world_body]   (w.r.t. the right perturbation [omega; v])
/// exact at any residual: the translation of T * Exp(xi) is t + R Jl(omega) v.

#include "lcl/core/factor.hpp"

namespace lcl {

class PositionPriorFactor final : public UnaryFactor<3, SE3> {
 public:
  /// `p_world`: measured position of the body origin in the world frame (m). `noise_model` is
  /// 3-dimensional, over world x, y, z; throws InvalidArgument otherwise, NumericalError if
  /// `p_world` is not finite.
  PositionPriorFactor(Key key, const Vector3& p_world, NoiseModel noise_model);

  Residual evaluateError(const SE3& T_world_body, Jacobian1* J_e_T = nullptr) const override;

  const Vector3& measured() const { return p_world_; }
  void print(std::ostream& os) const override;

 private:
  Vector3 p_world_;
};

}  // namespace lcl
