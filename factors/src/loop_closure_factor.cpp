#include "lcl/factors/loop_closure_factor.hpp"

#include <memory>

namespace lcl {
RobustKernelPtr LoopClosureFactor::defaultKernel() {
  static const RobustKernelPtr kernel = std::make_shared<CauchyKernel>(kDefaultCauchyParameter);
  return kernel;
}

LoopClosureFactor::LoopClosureFactor(Key key_i, Key key_j, const SE3& T_i_j,
                                     const NoiseModel& noise_model)
    : LoopClosureFactor(key_i, key_j, T_i_j, noise_model,
                        noise_model.isRobust() ? noise_model.kernel() : defaultKernel()) {}

LoopClosureFactor::LoopClosureFactor(Key key_i, Key key_j, const SE3& T_i_j,
                                     const NoiseModel& noise_model, RobustKernelPtr kernel)
    : BetweenFactor(key_i, key_j, T_i_j, noise_model.withKernel(std::move(kernel))) {}

void LoopClosureFactor::print(std::ostream& os) const {
  os << "LoopClosureFactor(" << keys()[0] << ", " << keys()[1] << ", " << measured() << ", "
     << (noiseModel().isRobust() ? noiseModel().kernel()->name() : std::string("gaussian")) << ")";
}

}  // namespace lcl
