#pragma once
/// @file loop_closure_factor.hpp
/// A loop closure: a BetweenFactor (same residual and exact Jacobians, docs/math/factors.md,
/// eq. between) whose noise model is robust by default, because place recognition produces
/// false positives that a Gaussian would pull the whole trajectory towards.
///
/// Default kernel: Cauchy, `rho(d) = k^2/2 log(1 + d^2/k^2)` on the whitened norm d, with
/// k = kDefaultCauchyParameter = 2.3849 (95 % asymptotic efficiency on Gaussian inliers). A
/// closure 10 sigma off gets weight 1/(1 + 100/k^2) ≈ 0.05. Pass another kernel
/// (GemanMcClureKernel, DcsKernel, ...; docs/math/robust_kernels.md) to change it, or nullptr
/// for a Gaussian closure. Without a kernel argument, a kernel already on `noise_model` is kept
/// (the default applies to a Gaussian one); a kernel argument replaces it.

#include "lcl/core/robust_kernel.hpp"
#include "lcl/factors/between_factor.hpp"

namespace lcl {

class LoopClosureFactor final : public BetweenFactor {
 public:
  /// Cauchy parameter of the default kernel (whitened units, i.e. standard deviations).
  static constexpr double kDefaultCauchyParameter = 2.3849;

  /// The default kernel: CauchyKernel(kDefaultCauchyParameter).
  static RobustKernelPtr defaultKernel();

  /// `T_i_j`: measured pose of frame j in frame i. `noise_model`: 6-dimensional, over the
  /// [omega; v] residual; its own kernel, or defaultKernel() if it has none.
  LoopClosureFactor(Key key_i, Key key_j, const SE3& T_i_j, const NoiseModel& noise_model);
  /// As above with `kernel` instead of any on `noise_model` (nullptr = Gaussian).
  LoopClosureFactor(Key key_i, Key key_j, const SE3& T_i_j, const NoiseModel& noise_model,
                    RobustKernelPtr kernel);

  void print(std::ostream& os) const override;
};

}  // namespace lcl
