#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "lcl/core/robust_kernel.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"

namespace lcl::frontends {
namespace {

void requirePositive(const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidArgument(std::string(name) + " must be > 0 and finite, got " +
                          numberForMessage(value));
  }
}

/// Below a micrometre or microradian no sensor measures, and the information (1e12 and more)
/// against the SCR priors' (about 1) leaves the factorization too few digits: a rotation sigma
/// of 1e-8 made the smoother find the system singular.
constexpr double kMinSigma = 1e-6;

void requireSigma(const char* name, double value) {
  requirePositive(name, value);
  if (value < kMinSigma) {
    throw InvalidArgument(std::string(name) + " must be at least 1e-6, got " +
                          numberForMessage(value) +
                          " (a smaller sigma leaves the solver a numerically singular system)");
  }
}

/// A rotation error is at most pi: a larger sigma says nothing more and only makes the
/// information so small that the solver sees an unconstrained rotation.
void requireRotationSigma(const char* name, double value) {
  requireSigma(name, value);
  if (value > kPi) {
    throw InvalidArgument(std::string(name) + " must be at most pi, got " +
                          numberForMessage(value));
  }
}

}  // namespace

void OdometryNoiseParams::validate() const {
  requireRotationSigma("odometry rotation_sigma_rad", rotation_sigma_rad);
  requireSigma("odometry translation_sigma_m", translation_sigma_m);
  if (!(translation_sigma_per_m >= 0.0) || !std::isfinite(translation_sigma_per_m)) {
    throw InvalidArgument("odometry translation_sigma_per_m must be >= 0 and finite, got " +
                          numberForMessage(translation_sigma_per_m));
  }
  requirePositive("odometry max_step_m", max_step_m);
  requirePositive("odometry max_step_rad", max_step_rad);
}

double odometryTranslationSigma(const OdometryNoiseParams& params, double step_m) {
  return std::hypot(params.translation_sigma_m, params.translation_sigma_per_m * step_m);
}

RobustKernelPtr makeKernelOrGaussian(const std::string& name, double parameter) {
  if (name == "none") return nullptr;
  if (!isRobustKernelName(name)) {
    throw InvalidArgument("unknown robust kernel '" + name + "' (expected " +
                          robustKernelChoices("none") + ")");
  }
  return makeRobustKernel(name, parameter);
}

void ScrPriorParams::validate() const {
  covariance.validate();
  makeKernelOrGaussian(kernel, kernel_parameter);  // throws if invalid
}

void LoopClosureParams::validate() const {
  makeKernelOrGaussian(kernel, kernel_parameter);  // throws if invalid
}

void RetractionParams::validate() const {
  if (recheck_after_frames < 0) {
    throw InvalidArgument("retraction recheck_after_frames must be >= 0, got " +
                          std::to_string(recheck_after_frames));
  }
  if (!(quantile > 0.0 && quantile < 1.0)) {
    throw InvalidArgument("retraction quantile must be in (0, 1), got " +
                          numberForMessage(quantile));
  }
}

void RecoveryParams::validate() const {
  if (window_frames < 1) {
    throw InvalidArgument("recovery window_frames must be >= 1, got " +
                          std::to_string(window_frames));
  }
  if (decision_frames < window_frames) {
    throw InvalidArgument(
        "recovery decision_frames must be >= window_frames = " + std::to_string(window_frames) +
        ", got " + std::to_string(decision_frames));
  }
  if (!(win_ratio >= 1.0) || !std::isfinite(win_ratio)) {
    throw InvalidArgument("recovery win_ratio must be >= 1 and finite, got " +
                          numberForMessage(win_ratio));
  }
  if (win_margin < 0) {
    throw InvalidArgument("recovery win_margin must be >= 0, got " + std::to_string(win_margin));
  }
  if (!(adopt_quantile > 0.0 && adopt_quantile < 1.0)) {
    throw InvalidArgument("recovery adopt_quantile must be in (0, 1), got " +
                          numberForMessage(adopt_quantile));
  }
}

void FusionParams::validateAnchor() const {
  anchor.validate();
  requireRotationSigma("first_pose_sigma_rad", first_pose_sigma_rad);
  requireSigma("first_pose_sigma_m", first_pose_sigma_m);
}

void FusionParams::validateQueryBudget() const {
  if (!(max_query_fraction >= 0.0 && max_query_fraction <= 1.0)) {
    throw InvalidArgument("max_query_fraction must be in [0, 1], got " +
                          numberForMessage(max_query_fraction));
  }
}

void FusionParams::validate() const {
  odometry.validate();
  odometry_bias.validate();
  scr.validate();
  validateAnchor();
  retraction.validate();
  recovery.validate();
  loops.validate();
  smoother.validate();
  validateQueryBudget();
  if (log_every_frames < 1) {
    throw InvalidArgument("log_every_frames must be >= 1, got " + std::to_string(log_every_frames));
  }
}

}  // namespace lcl::frontends
