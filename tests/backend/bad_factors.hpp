#pragma once
// User factors that break the Factor contract, for the optimizers' input checks.

#include <limits>

#include "lcl/core/factor.hpp"

namespace lcl::backend::testing {

/// A prior whose residual is not finite (the factors of lcl refuse a non-finite measurement
/// when they are made; a user's factor may still compute one).
class NanPrior final : public UnaryFactor<6, SE3> {
 public:
  explicit NanPrior(Key key) : UnaryFactor(key, NoiseModel::Isotropic(6, 1.0)) {}
  Residual evaluateError(const SE3&, Jacobian1* J) const override {
    if (J) J->setIdentity();
    return Residual::Constant(std::numeric_limits<double>::quiet_NaN());
  }
};

/// linearize() returns a 6x7 block for an SE3 variable (6 tangent entries).
class WrongShapePrior final : public Factor {
 public:
  explicit WrongShapePrior(Key key) : Factor({key}) {}
  int dim() const override { return 6; }
  double error(const Values&) const override { return 0.0; }
  void linearize(const Values&, LinearizedFactor& out) const override {
    out.residual = VectorX::Zero(6);
    out.jacobians.assign(1, MatrixX::Identity(6, 7));
  }
};

}  // namespace lcl::backend::testing
