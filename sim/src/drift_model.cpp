#include "lcl/sim/drift_model.hpp"

#include <cmath>

#include "lcl/core/exceptions.hpp"
#include "random.hpp"
#include "validation.hpp"

namespace lcl::sim {

void DriftParams::validate() const {
  using namespace detail;
  constexpr const char* kWhere = "DriftParams";
  if (!std::isfinite(scale_bias) || scale_bias <= -1.0) {
    throw InvalidArgument(describe(kWhere, "scale_bias", scale_bias) + ": must be finite and > -1");
  }
  requireNonNegative(kWhere, "scale_walk_per_sqrt_m", scale_walk_per_sqrt_m);
  if (!std::isfinite(yaw_bias_rad_per_m)) {
    throw InvalidArgument(describe(kWhere, "yaw_bias_rad_per_m", yaw_bias_rad_per_m) +
                          ": must be finite");
  }
  requireNonNegative(kWhere, "yaw_walk_rad_per_m_per_sqrt_m", yaw_walk_rad_per_m_per_sqrt_m);
  requireNonNegative(kWhere, "translation_noise_m_per_sqrt_m", translation_noise_m_per_sqrt_m);
  requireNonNegative(kWhere, "rotation_noise_rad_per_sqrt_m", rotation_noise_rad_per_sqrt_m);
  requireUnitVector(kWhere, "yaw_axis_body", yaw_axis_body);
}

Trajectory simulateDrift(const Trajectory& gt, const DriftParams& params) {
  params.validate();
  if (gt.empty()) throw InvalidArgument("simulateDrift: empty ground truth");
  detail::Rng rng(params.seed);
  auto gaussian3 = [&rng](double sd) {
    return Vector3(rng.normal(0.0, sd), rng.normal(0.0, sd), rng.normal(0.0, sd));
  };

  Trajectory odom(gt.size());
  odom[0].t = gt[0].t;
  double scale_walk = 0.0;  // unitless
  double yaw_walk = 0.0;    // rad/m
  for (std::size_t k = 1; k < gt.size(); ++k) {
    const SE3 T_prev_curr = gt[k - 1].T_ref_body.between(gt[k].T_ref_body);
    const double step_m = T_prev_curr.translation().norm();
    const double sqrt_step = std::sqrt(step_m);

    scale_walk += rng.normal(0.0, params.scale_walk_per_sqrt_m * sqrt_step);
    yaw_walk += rng.normal(0.0, params.yaw_walk_rad_per_m_per_sqrt_m * sqrt_step);
    const double scale_error = params.scale_bias + scale_walk;
    const double yaw_rate_error = params.yaw_bias_rad_per_m + yaw_walk;

    const Vector3 t_noisy = (1.0 + scale_error) * T_prev_curr.translation() +
                            gaussian3(params.translation_noise_m_per_sqrt_m * sqrt_step);
    const Vector3 omega_error = params.yaw_axis_body * (yaw_rate_error * step_m) +
                                gaussian3(params.rotation_noise_rad_per_sqrt_m * sqrt_step);
    const SE3 T_prev_curr_noisy(T_prev_curr.rotation() * SO3::Exp(omega_error), t_noisy);

    odom[k].t = gt[k].t;
    odom[k].T_ref_body = odom[k - 1].T_ref_body * T_prev_curr_noisy;
  }
  return odom;
}

}  // namespace lcl::sim
