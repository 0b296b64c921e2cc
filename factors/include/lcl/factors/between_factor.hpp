#pragma once
/// @file between_factor.hpp
/// Relative-pose constraint between two poses, e.g. odometry: measures `T_i_j`, the pose of
/// frame j in frame i. Residual (docs/math/factors.md, eq. between):
///   e = Log(T_i_j_meas^-1 * T_world_i^-1 * T_world_j)
///   J_e_Ti = -Jr^-1(e) Ad(T_world_j^-1 T_world_i),   J_e_Tj = Jr^-1(e)
/// exact at any residual, not only near zero.

#include "lcl/core/factor.hpp"

namespace lcl {

class BetweenFactor : public BinaryFactor<6, SE3, SE3> {
 public:
  /// `noise_model` is over the [omega; v] tangent of the residual (6-dimensional).
  BetweenFactor(Key key_i, Key key_j, const SE3& T_i_j, NoiseModel noise_model);

  Residual evaluateError(const SE3& T_world_i, const SE3& T_world_j, Jacobian1* J_e_Ti = nullptr,
                         Jacobian2* J_e_Tj = nullptr) const override;

  const SE3& measured() const { return T_i_j_; }
  void print(std::ostream& os) const override;

 private:
  SE3 T_i_j_;
};

}  // namespace lcl
