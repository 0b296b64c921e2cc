#pragma once
// User factors that break the Factor contract, for the optimizers' input checks.

#include "lcl/core/factor.hpp"

namespace lcl::backend::testing {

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
