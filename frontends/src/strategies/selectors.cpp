#include "lcl/frontends/strategies/selectors.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

double positionSigma(const Matrix6& covariance) {
  return std::sqrt(
      std::max(0.0, covariance.block<3, 3>(kTranslationOffset, kTranslationOffset).trace()));
}

bool DenseSelector::select(FrameAccess& /*frames*/, std::size_t /*i*/) { return true; }

IntervalSelector::IntervalSelector(std::size_t interval) : interval_(interval) {
  if (interval_ < 1) {
    throw InvalidArgument("IntervalSelector: interval must be >= 1, got " +
                          std::to_string(interval_));
  }
}

bool IntervalSelector::select(FrameAccess& /*frames*/, std::size_t i) { return i % interval_ == 0; }

void TurningSelectorParams::validate() const {
  if (keyframe_win_len < 1) {
    throw InvalidArgument("keyframe_win_len must be >= 1, got " + std::to_string(keyframe_win_len));
  }
  if (!(angle_thresh_rad > 0.0) || !std::isfinite(angle_thresh_rad)) {
    throw InvalidArgument("angle_thresh_rad must be > 0 and finite, got " +
                          numberForMessage(angle_thresh_rad));
  }
  if (post_turn_skip_frames < 0) {
    throw InvalidArgument("post_turn_skip_frames must be >= 0, got " +
                          std::to_string(post_turn_skip_frames));
  }
}

TurningSelector::TurningSelector(const TurningSelectorParams& params)
    : params_(params),
      half_window_(static_cast<std::size_t>(std::max(0, (params.keyframe_win_len - 1) / 2))) {
  params_.validate();
}

std::size_t TurningSelector::delay() const { return half_window_; }

double TurningSelector::windowRotation(const FrameAccess& frames, std::size_t i) const {
  // ΔR_j is the rotation from frame j - 1 to j, so the first usable j is 1.
  const std::size_t first = std::max<std::size_t>(1, i >= half_window_ ? i - half_window_ : 0);
  const std::size_t last = std::min(frames.newest(), i + half_window_);
  double sum = 0.0;
  for (std::size_t j = first; j <= last; ++j) {
    sum += frames.slamPose(j - 1).rotation().between(frames.slamPose(j).rotation()).angle();
  }
  return sum;
}

bool TurningSelector::select(FrameAccess& frames, std::size_t i) {
  if (last_key_ && i <= *last_key_ + static_cast<std::size_t>(params_.post_turn_skip_frames)) {
    return false;
  }
  if (windowRotation(frames, i) <= params_.angle_thresh_rad) return false;
  last_key_ = i;
  return true;
}

void UncertaintySelectorParams::validate() const {
  if (!(sigma_budget_m > 0.0) || !std::isfinite(sigma_budget_m)) {
    throw InvalidArgument("sigma_budget_m must be > 0 and finite, got " +
                          numberForMessage(sigma_budget_m));
  }
  if (min_gap_frames < 0) {
    throw InvalidArgument("min_gap_frames must be >= 0, got " + std::to_string(min_gap_frames));
  }
}

UncertaintySelector::UncertaintySelector(const UncertaintySelectorParams& params)
    : params_(params) {
  params_.validate();
}

bool UncertaintySelector::select(FrameAccess& frames, std::size_t i) {
  if (last_selected_ && i < *last_selected_ + static_cast<std::size_t>(params_.min_gap_frames)) {
    return false;
  }
  if (positionSigma(frames.marginalCovariance(i)) <= params_.sigma_budget_m) return false;
  last_selected_ = i;
  return true;
}

}  // namespace lcl::frontends
