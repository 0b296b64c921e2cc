#pragma once
/// @file segment_filter.hpp
/// Beyond the paper: rejects the bursts of mutually consistent wrong SCR poses that an SCR
/// localizer out of its training domain produces (DESIGN.md, strategies; docs/strategies.md).
///
/// The SCR stream is cut into segments at jumps: two consecutive candidates (at most
/// `max_link_gap_frames` apart) whose relative SCR motion disagrees with the SLAM motion
/// between them by more than `jump_translation_m` or `jump_rotation_rad`. Inside a segment the
/// SCR poses agree with each other, so the question is only which segments are right. A segment
/// that jumps away from a trusted segment (one whose poses became priors) to a pose farther
/// from the fused estimate than that segment's last pose is suspect: the fused estimate, which
/// followed the trusted segment, says the jump went wrong. Every pose of a suspect segment is
/// rejected until the estimate has become uncertain enough for the jump to be its own drift
/// (`release_sigmas` times the marginal's RMS position and rotation errors, sqrt of the traces,
/// cover the jump's translation and rotation); after that, or in any other segment, the filter
/// passes and the Mahalanobis gate decides pose by pose. A gap in the SCR stream longer than
/// `max_link_gap_frames` inside a suspect segment keeps the suspicion, unless the first pose
/// after it lies closer to the estimate than the last one before it.
///
/// A burst ends with a jump back from a segment without priors, which the filter passes, so
/// the true poses after it are judged by the gate against the estimate that odometry carried
/// through the burst. Candidates further apart than `max_link_gap_frames` (sparse selectors)
/// start a new segment without suspicion, so the filter only acts on dense input.

#include <cstddef>
#include <string>

#include "lcl/frontends/strategies/filters.hpp"

namespace lcl::frontends {

struct SegmentFilterParams {
  /// A translation disagreement above this between consecutive SCR and SLAM motions is a jump.
  double jump_translation_m = 3.0;
  /// A rotation disagreement above this (angle of the relative-motion difference) is a jump.
  double jump_rotation_rad = 0.25;
  /// Consecutive candidates further apart than this are not compared (no jump test).
  int max_link_gap_frames = 5;
  /// A suspect segment is released (judged by the gate) once this many RMS errors of the frame's
  /// marginal cover the jump's translation (position block) and rotation (rotation block).
  double release_sigmas = 1.0;
  /// Throws InvalidArgument naming the parameter and value (thresholds > 0, frames >= 1).
  void validate() const;
};

class SegmentFilter final : public Filter {
 public:
  explicit SegmentFilter(const SegmentFilterParams& params);
  std::size_t delay() const override { return 0; }
  FilterVerdict check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) override;
  void observe(std::size_t frame, bool accepted) override;
  std::string name() const override { return "segment"; }

  /// Segments started so far (jumps + unlinked starts), for logs and tests.
  std::size_t segments() const { return segments_; }

 private:
  /// Squared Mahalanobis distance of an SCR pose from the fused estimate of its frame.
  static double innovation(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr);

  SegmentFilterParams params_;
  bool has_previous_ = false;
  std::size_t previous_frame_ = 0;
  ScrMeasurement previous_scr_;
  std::size_t segments_ = 0;
  /// Priors accepted from the current segment.
  std::size_t segment_accepted_ = 0;
  bool suspect_ = false;
  double suspect_jump_m_ = 0.0;
  double suspect_jump_rad_ = 0.0;
};

}  // namespace lcl::frontends
