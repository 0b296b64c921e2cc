#include "lcl/frontends/strategies/filters.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {
namespace {

std::size_t halfWindow(int window_len) {
  return static_cast<std::size_t>(std::max(0, (window_len - 1) / 2));
}

/// Frames i - h .. i + h clipped to [0, newest].
struct WindowRange {
  std::size_t first;
  std::size_t last;
};

WindowRange windowAround(const FrameAccess& frames, std::size_t i, std::size_t h) {
  return {i >= h ? i - h : 0, std::min(frames.newest(), i + h)};
}

bool withinThresholds(const FilterVerdict& v, const WindowFilterParams& p) {
  return v.translation_stat <= p.translation_thresh_m && v.rotation_stat <= p.rotation_thresh_rad;
}

/// CDF of chi-square with 6 dof: P(3, x/2) = 1 - e^{-x/2} (1 + x/2 + x²/8).
double chiSquare6Cdf(double x) {
  const double h = 0.5 * x;
  return 1.0 - std::exp(-h) * (1.0 + h + 0.5 * h * h);
}

}  // namespace

void WindowFilterParams::validate() const {
  if (window_len < 1) {
    throw InvalidArgument("window_len must be >= 1, got " + std::to_string(window_len));
  }
  if (!(translation_thresh_m > 0.0) || !std::isfinite(translation_thresh_m)) {
    throw InvalidArgument("translation_thresh_m must be > 0 and finite, got " +
                          numberForMessage(translation_thresh_m));
  }
  if (!(rotation_thresh_rad > 0.0) || !std::isfinite(rotation_thresh_rad)) {
    throw InvalidArgument("rotation_thresh_rad must be > 0 and finite, got " +
                          numberForMessage(rotation_thresh_rad));
  }
  if (!(uncertainty_scale >= 0.0) || !std::isfinite(uncertainty_scale)) {
    throw InvalidArgument("uncertainty_scale must be >= 0 and finite, got " +
                          numberForMessage(uncertainty_scale));
  }
  if (!(bypass_sigma_m >= 0.0) || !std::isfinite(bypass_sigma_m)) {
    throw InvalidArgument("bypass_sigma_m must be >= 0 and finite, got " +
                          numberForMessage(bypass_sigma_m));
  }
}

MotionConsistencyFilter::MotionConsistencyFilter(const WindowFilterParams& params)
    : params_(params), half_window_(halfWindow(params.window_len)) {
  params_.validate();
}

FilterVerdict MotionConsistencyFilter::check(FrameAccess& frames, std::size_t i,
                                             const ScrMeasurement& scr) {
  if (params_.bypass_sigma_m > 0.0 &&
      positionSigma(frames.marginalCovariance(i)) > params_.bypass_sigma_m) {
    FilterVerdict bypassed;
    bypassed.accepted = true;
    return bypassed;
  }
  const WindowRange range = windowAround(frames, i, half_window_);
  const SE3& T_slam_i = frames.slamPose(i);
  double scr_distance = 0.0, scr_angle = 0.0, slam_distance = 0.0, slam_angle = 0.0;
  for (std::size_t k = range.first; k <= range.last; ++k) {
    if (k == i) continue;
    const std::optional<ScrMeasurement>& scr_k = frames.scr(k);
    if (!scr_k) continue;
    const SE3& T_slam_k = frames.slamPose(k);
    scr_distance += (scr.T_world_body.translation() - scr_k->T_world_body.translation()).norm();
    scr_angle += scr.T_world_body.rotation().between(scr_k->T_world_body.rotation()).angle();
    slam_distance += (T_slam_i.translation() - T_slam_k.translation()).norm();
    slam_angle += T_slam_i.rotation().between(T_slam_k.rotation()).angle();
  }
  FilterVerdict verdict;
  verdict.translation_stat = std::abs(scr_distance - slam_distance);
  verdict.rotation_stat = std::abs(scr_angle - slam_angle);
  verdict.accepted = withinThresholds(verdict, params_);
  return verdict;
}

WindowMeanFilter::WindowMeanFilter(const WindowFilterParams& params)
    : params_(params), half_window_(halfWindow(params.window_len)) {
  params_.validate();
}

FilterVerdict WindowMeanFilter::check(FrameAccess& frames, std::size_t i,
                                      const ScrMeasurement& scr) {
  const WindowRange range = windowAround(frames, i, half_window_);
  Vector3 sum_translation = Vector3::Zero();
  Vector3 sum_rotation = Vector3::Zero();
  int count = 0;
  for (std::size_t k = range.first; k <= range.last; ++k) {
    const SE3* T_scr_k = nullptr;
    if (k == i) {
      T_scr_k = &scr.T_world_body;
    } else if (const std::optional<ScrMeasurement>& scr_k = frames.scr(k)) {
      T_scr_k = &scr_k->T_world_body;
    }
    if (!T_scr_k) continue;
    const SE3 T_est_k = frames.estimate(k);
    sum_translation += T_scr_k->translation() - T_est_k.translation();
    // World-frame rotation difference R_scr R_est^T.
    sum_rotation += (T_scr_k->rotation() * T_est_k.rotation().inverse()).Log();
    ++count;
  }
  FilterVerdict verdict;
  verdict.translation_stat = (sum_translation / count).norm();
  verdict.rotation_stat = (sum_rotation / count).norm();
  WindowFilterParams thresholds = params_;
  if (params_.uncertainty_scale > 0.0) {
    const Matrix6 marginal = frames.marginalCovariance(i);
    const double rotation_sigma = std::sqrt(std::max(0.0, marginal.block<3, 3>(0, 0).trace()));
    thresholds.translation_thresh_m += params_.uncertainty_scale * positionSigma(marginal);
    thresholds.rotation_thresh_rad += params_.uncertainty_scale * rotation_sigma;
  }
  verdict.accepted = withinThresholds(verdict, thresholds);
  return verdict;
}

void MahalanobisGateParams::validate() const {
  if (!(quantile > 0.0 && quantile < 1.0)) {
    throw InvalidArgument("gate quantile must be in (0, 1), got " + numberForMessage(quantile));
  }
}

MahalanobisGate::MahalanobisGate(const MahalanobisGateParams& params) {
  params.validate();
  threshold_ = chiSquare6Quantile(params.quantile);
}

FilterVerdict MahalanobisGate::check(FrameAccess& frames, std::size_t i,
                                     const ScrMeasurement& scr) {
  const SE3 T_est = frames.estimate(i);
  const Vector6 r = T_est.between(scr.T_world_body).Log();
  const Matrix6 covariance = frames.marginalCovariance(i) + frames.scrCovariance(scr);
  FilterVerdict verdict;
  verdict.translation_stat = mahalanobisSquared(r, covariance);
  verdict.accepted = verdict.translation_stat <= threshold_;
  return verdict;
}

double mahalanobisSquared(const Vector6& r, const Matrix6& covariance) {
  const Eigen::LLT<Matrix6> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw NumericalError("Mahalanobis distance: covariance is not positive definite");
  }
  return r.dot(llt.solve(r));
}

double chiSquare6Quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw InvalidArgument("chi-square quantile: p must be in (0, 1), got " + numberForMessage(p));
  }
  double lo = 0.0, hi = 1.0;
  while (chiSquare6Cdf(hi) < p) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chiSquare6Cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace lcl::frontends
