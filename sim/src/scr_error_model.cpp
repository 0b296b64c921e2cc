#include "lcl/sim/scr_error_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "random.hpp"
#include "scr_burst_schedule.hpp"
#include "validation.hpp"

namespace lcl::sim {
namespace {

using detail::Rng;

// Axes the error components live on: world up and two horizontal axes; body yaw and two tilt
// axes.
struct ErrorAxes {
  Vector3 up_world, h1_world, h2_world;
  Vector3 yaw_body, tilt1_body, tilt2_body;
};

// Two unit vectors completing `n` to a right-handed orthonormal basis.
void completeBasis(const Vector3& n, Vector3& a, Vector3& b) {
  const Vector3 seed = std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  a = n.cross(seed).normalized();
  b = n.cross(a);
}

ErrorAxes errorAxes(const Trajectory& gt, const Vector3& yaw_axis_body) {
  ErrorAxes axes;
  Vector3 up_sum = Vector3::Zero();
  for (const StampedPose& p : gt) up_sum += p.T_ref_body.rotation() * yaw_axis_body;
  axes.up_world = up_sum.norm() > 1e-9 ? Vector3(up_sum.normalized()) : yaw_axis_body;
  completeBasis(axes.up_world, axes.h1_world, axes.h2_world);
  axes.yaw_body = yaw_axis_body;
  completeBasis(yaw_axis_body, axes.tilt1_body, axes.tilt2_body);
  return axes;
}

// The rigid offset of one burst: yaw `psi` about the world up axis through `pivot`, then a
// shift `shift`: p -> R (p - pivot) + pivot + shift.
SE3 wrongPlace(const ErrorAxes& axes, const Vector3& pivot, const Vector3& shift, double psi) {
  const SO3 R = SO3::Exp(axes.up_world * psi);
  return SE3(R, pivot + shift - R * pivot);
}

SE3 drawWrongPlace(const ScrErrorParams& p, const ErrorAxes& axes, const Vector3& pivot, Rng& rng) {
  const double offset = rng.logUniform(p.burst_offset_min_m, p.burst_offset_max_m);
  const double direction = rng.uniform(0.0, 2.0 * kPi);
  const Vector3 shift =
      offset * (std::cos(direction) * axes.h1_world + std::sin(direction) * axes.h2_world);
  double psi = rng.logUniform(p.burst_yaw_min_rad, p.burst_yaw_max_rad);
  if (rng.bernoulli(0.5)) psi = -psi;
  if (rng.bernoulli(p.burst_flip_probability)) psi += kPi;
  return wrongPlace(axes, pivot, shift, psi);
}

double clampRatio(double r) { return std::clamp(r, 0.02, 0.99); }

}  // namespace

void FitStatsParams::validate() const {
  using namespace detail;
  constexpr const char* kWhere = "FitStatsParams";
  requireInRange(kWhere, "ratio_at_zero_error", ratio_at_zero_error, 0.0, 1.0);
  requireNonNegative(kWhere, "ratio_per_error", ratio_per_error);
  requireNonNegative(kWhere, "ratio_noise", ratio_noise);
  requireNonNegative(kWhere, "rmse_at_zero_error_m", rmse_at_zero_error_m);
  requireNonNegative(kWhere, "rmse_per_error_m", rmse_per_error_m);
  requireNonNegative(kWhere, "rmse_noise_m", rmse_noise_m);
  requireInRange(kWhere, "burst_ratio_mean", burst_ratio_mean, 0.0, 1.0);
  requireNonNegative(kWhere, "burst_ratio_sd", burst_ratio_sd);
  requireNonNegative(kWhere, "burst_rmse_mean_m", burst_rmse_mean_m);
  requireNonNegative(kWhere, "burst_rmse_sd_m", burst_rmse_sd_m);
  requirePositive(kWhere, "points_mean", points_mean);
  requireNonNegative(kWhere, "points_sd", points_sd);
}

void ScrErrorParams::validate() const {
  using namespace detail;
  constexpr const char* kWhere = "ScrErrorParams";
  requireNonNegative(kWhere, "horizontal_sigma_m", horizontal_sigma_m);
  requireNonNegative(kWhere, "vertical_sigma_m", vertical_sigma_m);
  requireNonNegative(kWhere, "yaw_sigma_rad", yaw_sigma_rad);
  requireNonNegative(kWhere, "tilt_sigma_rad", tilt_sigma_rad);
  requirePositive(kWhere, "correlation_length_m", correlation_length_m);
  requireNonNegative(kWhere, "white_translation_sigma_m", white_translation_sigma_m);
  requireNonNegative(kWhere, "white_rotation_sigma_rad", white_rotation_sigma_rad);
  requireInRange(kWhere, "burst_fraction", burst_fraction, 0.0, 0.95);
  requireInRange(kWhere, "burst_min_frames", burst_min_frames, 1, 1e9);
  requireInRange(kWhere, "burst_max_frames", burst_max_frames, 1, 1e9);
  requireOrdered(kWhere, "burst_min_frames", burst_min_frames, "burst_max_frames",
                 burst_max_frames);
  requirePositive(kWhere, "burst_offset_min_m", burst_offset_min_m);
  requirePositive(kWhere, "burst_offset_max_m", burst_offset_max_m);
  requireOrdered(kWhere, "burst_offset_min_m", burst_offset_min_m, "burst_offset_max_m",
                 burst_offset_max_m);
  requirePositive(kWhere, "burst_yaw_min_rad", burst_yaw_min_rad);
  requireInRange(kWhere, "burst_yaw_max_rad", burst_yaw_max_rad, burst_yaw_min_rad, kPi);
  requireInRange(kWhere, "burst_flip_probability", burst_flip_probability, 0.0, 1.0);
  fit.validate();
  requireUnitVector(kWhere, "yaw_axis_body", yaw_axis_body);
}

ScrSimResult simulateScr(const Trajectory& gt, const ScrErrorParams& params) {
  params.validate();
  if (gt.empty()) throw InvalidArgument("simulateScr: empty ground truth");
  const ScrErrorParams& p = params;
  const FitStatsParams& fit = p.fit;
  Rng rng(p.seed);
  const ErrorAxes axes = errorAxes(gt, p.yaw_axis_body);
  const std::vector<double> distance_m = distanceTravelled(gt);

  // Step 1: where the bursts are, and the wrong place each one shows.
  const std::vector<detail::BurstSpan> bursts = detail::scheduleBursts(
      gt.size(), p.burst_fraction, p.burst_min_frames, p.burst_max_frames, rng);
  std::vector<int> burst_of(gt.size(), -1);
  std::vector<SE3> T_wrong_world;
  ScrSimResult result;
  for (std::size_t b = 0; b < bursts.size(); ++b) {
    const Vector3& pivot = gt[(bursts[b].begin + bursts[b].end) / 2].T_ref_body.translation();
    T_wrong_world.push_back(drawWrongPlace(p, axes, pivot, rng));
    for (std::size_t k = bursts[b].begin; k < bursts[b].end; ++k) burst_of[k] = static_cast<int>(b);
    result.burst_frames += bursts[b].end - bursts[b].begin;
  }
  result.burst_count = bursts.size();

  // Step 2: the correlated error, an OU process over distance, started stationary.
  // Components: [yaw, tilt1, tilt2] (rad, body), [h1, h2, up] (m, world).
  const std::array<double, 6> sigma = {p.yaw_sigma_rad,      p.tilt_sigma_rad,
                                       p.tilt_sigma_rad,     p.horizontal_sigma_m,
                                       p.horizontal_sigma_m, p.vertical_sigma_m};
  std::array<double, 6> x{};
  for (int i = 0; i < 6; ++i) x[i] = rng.normal(0.0, sigma[i]);

  // RMS of the normal error, to express an error as a multiple of the typical one.
  const double rms_translation =
      std::max(1e-9, std::sqrt(2 * p.horizontal_sigma_m * p.horizontal_sigma_m +
                               p.vertical_sigma_m * p.vertical_sigma_m +
                               3 * p.white_translation_sigma_m * p.white_translation_sigma_m));
  const double rms_rotation = std::max(
      1e-9, std::sqrt(p.yaw_sigma_rad * p.yaw_sigma_rad + 2 * p.tilt_sigma_rad * p.tilt_sigma_rad +
                      3 * p.white_rotation_sigma_rad * p.white_rotation_sigma_rad));

  result.frames.resize(gt.size());
  for (std::size_t k = 0; k < gt.size(); ++k) {
    if (k > 0) {
      const double phi = std::exp(-(distance_m[k] - distance_m[k - 1]) / p.correlation_length_m);
      const double innovation = std::sqrt(std::max(0.0, 1.0 - phi * phi));
      for (int i = 0; i < 6; ++i) x[i] = phi * x[i] + innovation * rng.normal(0.0, sigma[i]);
    }
    const Vector3 white_r(rng.normal(0.0, p.white_rotation_sigma_rad),
                          rng.normal(0.0, p.white_rotation_sigma_rad),
                          rng.normal(0.0, p.white_rotation_sigma_rad));
    const Vector3 white_t(rng.normal(0.0, p.white_translation_sigma_m),
                          rng.normal(0.0, p.white_translation_sigma_m),
                          rng.normal(0.0, p.white_translation_sigma_m));
    const double fit_noise_ratio = rng.normal();
    const double fit_noise_rmse = rng.normal();
    const double fit_noise_points = rng.normal();

    const SE3& T_world_gt = gt[k].T_ref_body;
    ScrFrame& out = result.frames[k];
    out.t = gt[k].t;
    out.in_burst = burst_of[k] >= 0;
    if (out.in_burst) {
      // Step 3a: a burst frame sits at its burst's wrong place, confidently.
      const SE3 T_world_wrong = T_wrong_world[static_cast<std::size_t>(burst_of[k])] * T_world_gt;
      out.T_world_body =
          SE3(T_world_wrong.rotation() * SO3::Exp(white_r), T_world_wrong.translation() + white_t);
      out.inlier_ratio = clampRatio(fit.burst_ratio_mean + fit.burst_ratio_sd * fit_noise_ratio);
      out.inlier_rmse_m =
          std::max(0.02, fit.burst_rmse_mean_m + fit.burst_rmse_sd_m * fit_noise_rmse);
    } else {
      // Step 3b: a normal frame carries the correlated error plus white noise, and its fit
      // degrades with the error.
      const Vector3 dtheta_body =
          x[0] * axes.yaw_body + x[1] * axes.tilt1_body + x[2] * axes.tilt2_body + white_r;
      const Vector3 dp_world =
          x[3] * axes.h1_world + x[4] * axes.h2_world + x[5] * axes.up_world + white_t;
      out.T_world_body =
          SE3(T_world_gt.rotation() * SO3::Exp(dtheta_body), T_world_gt.translation() + dp_world);
      const double z =
          0.5 * (dp_world.norm() / rms_translation + dtheta_body.norm() / rms_rotation);
      out.inlier_ratio = clampRatio(fit.ratio_at_zero_error - fit.ratio_per_error * z +
                                    fit.ratio_noise * fit_noise_ratio);
      out.inlier_rmse_m = std::max(0.02, fit.rmse_at_zero_error_m + fit.rmse_per_error_m * z +
                                             fit.rmse_noise_m * fit_noise_rmse);
    }
    out.num_points = static_cast<int>(
        std::max(50.0, std::round(fit.points_mean + fit.points_sd * fit_noise_points)));
  }
  return result;
}

Trajectory toTrajectory(const ScrSimResult& result) {
  Trajectory out;
  out.reserve(result.frames.size());
  for (const ScrFrame& f : result.frames) out.push_back({f.t, f.T_world_body});
  return out;
}

}  // namespace lcl::sim
