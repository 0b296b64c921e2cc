#include "lcl/frontends/strategies/segment_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

void SegmentFilterParams::validate() const {
  if (!(jump_translation_m > 0.0) || !std::isfinite(jump_translation_m)) {
    throw InvalidArgument("jump_translation_m must be > 0 and finite, got " +
                          numberForMessage(jump_translation_m));
  }
  if (!(jump_rotation_rad > 0.0) || !std::isfinite(jump_rotation_rad)) {
    throw InvalidArgument("jump_rotation_rad must be > 0 and finite, got " +
                          numberForMessage(jump_rotation_rad));
  }
  if (max_link_gap_frames < 1) {
    throw InvalidArgument("max_link_gap_frames must be >= 1, got " +
                          std::to_string(max_link_gap_frames));
  }
  if (!(release_sigmas > 0.0) || !std::isfinite(release_sigmas)) {
    throw InvalidArgument("release_sigmas must be > 0 and finite, got " +
                          numberForMessage(release_sigmas));
  }
}

SegmentFilter::SegmentFilter(const SegmentFilterParams& params) : params_(params) {
  params_.validate();
}

double SegmentFilter::innovation(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) {
  const Vector6 r = frames.estimate(i).between(scr.T_world_body).Log();
  return mahalanobisSquared(r, frames.marginalCovariance(i) + frames.scrCovariance(scr));
}

FilterVerdict SegmentFilter::check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) {
  FilterVerdict verdict;
  const bool linked = has_previous_ && i > previous_frame_ &&
                      i - previous_frame_ <= static_cast<std::size_t>(params_.max_link_gap_frames);
  bool new_segment = !linked;
  if (linked) {
    // Disagreement of the SCR motion with the SLAM motion from the previous candidate.
    const SE3 T_scr_motion = previous_scr_.T_world_body.between(scr.T_world_body);
    const SE3 T_slam_motion = frames.slamPose(previous_frame_).between(frames.slamPose(i));
    const SE3 T_disagreement = T_slam_motion.between(T_scr_motion);
    verdict.translation_stat = T_disagreement.translation().norm();
    verdict.rotation_stat = T_disagreement.rotation().angle();
    new_segment = verdict.translation_stat > params_.jump_translation_m ||
                  verdict.rotation_stat > params_.jump_rotation_rad;
    if (new_segment) {
      // A jump away from a trusted segment is suspect when it lands farther from the estimate.
      suspect_ = segment_accepted_ > 0 &&
                 innovation(frames, i, scr) > innovation(frames, previous_frame_, previous_scr_);
      suspect_jump_m_ = verdict.translation_stat;
      suspect_jump_rad_ = verdict.rotation_stat;
    }
  } else if (suspect_ && has_previous_) {
    // A gap in the SCR stream inside a suspect segment: the suspicion holds unless the new pose
    // lies closer to the estimate than the last suspect one (the burst ended in the gap).
    suspect_ = innovation(frames, i, scr) >= innovation(frames, previous_frame_, previous_scr_);
  }
  if (new_segment) {
    ++segments_;
    segment_accepted_ = 0;
  }
  // Released once the estimate is uncertain enough for the jump to be its own drift.
  if (suspect_) {
    const Matrix6 marginal = frames.marginalCovariance(i);
    const double rotation_sigma = std::sqrt(std::max(0.0, marginal.block<3, 3>(0, 0).trace()));
    suspect_ = params_.release_sigmas * positionSigma(marginal) < suspect_jump_m_ ||
               params_.release_sigmas * rotation_sigma < suspect_jump_rad_;
  }
  has_previous_ = true;
  previous_frame_ = i;
  previous_scr_ = scr;
  verdict.accepted = !suspect_;
  return verdict;
}

void SegmentFilter::observe(std::size_t /*frame*/, bool accepted) {
  if (accepted) ++segment_accepted_;
}

}  // namespace lcl::frontends
