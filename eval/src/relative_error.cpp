#include "lcl/eval/relative_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::eval {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;

// Ground-truth path length from frame 0 to each frame (m).
std::vector<double> pathDistances(const std::vector<SE3>& T_world_gt) {
  std::vector<double> distances(T_world_gt.size(), 0.0);
  for (std::size_t k = 1; k < T_world_gt.size(); ++k) {
    distances[k] =
        distances[k - 1] + (T_world_gt[k].translation() - T_world_gt[k - 1].translation()).norm();
  }
  return distances;
}

// First frame whose distance exceeds distances[first] + length, or size() if none.
std::size_t lastFrameOfSegment(const std::vector<double>& distances, std::size_t first,
                               double length) {
  for (std::size_t k = first; k < distances.size(); ++k) {
    if (distances[k] > distances[first] + length) return k;
  }
  return distances.size();
}

// The devkit's rotation error: acos of (trace - 1) / 2, clamped.
double rotationAngle(const SE3& E) {
  const Matrix3 R = E.rotation().matrix();
  const double d = 0.5 * (R.trace() - 1.0);
  return std::acos(std::max(-1.0, std::min(1.0, d)));
}

}  // namespace

void RelativeErrorParams::validate() const {
  if (step_frames == 0) throw InvalidArgument("RelativeErrorParams::step_frames must be > 0");
  for (const double length : segment_lengths_m) {
    if (!(length > 0.0) || !std::isfinite(length)) {
      throw InvalidArgument("RelativeErrorParams::segment_lengths_m: " + std::to_string(length) +
                            " is not a length > 0");
    }
  }
}

std::vector<SegmentError> kittiSegmentErrors(const std::vector<SE3>& T_world_est,
                                             const std::vector<SE3>& T_world_gt,
                                             const RelativeErrorParams& params) {
  params.validate();
  if (T_world_est.size() != T_world_gt.size()) {
    throw InvalidArgument("kittiSegmentErrors: " + std::to_string(T_world_est.size()) +
                          " estimated poses against " + std::to_string(T_world_gt.size()));
  }
  const std::vector<double> distances = pathDistances(T_world_gt);
  std::vector<SegmentError> segments;
  for (std::size_t first = 0; first < T_world_gt.size(); first += params.step_frames) {
    for (const double length : params.segment_lengths_m) {
      const std::size_t last = lastFrameOfSegment(distances, first, length);
      if (last == distances.size()) continue;
      const SE3 delta_gt = T_world_gt[first].between(T_world_gt[last]);
      const SE3 delta_est = T_world_est[first].between(T_world_est[last]);
      const SE3 E = delta_est.between(delta_gt);
      segments.push_back(
          {first, length, E.translation().norm() / length, rotationAngle(E) / length});
    }
  }
  return segments;
}

RelativeErrorSummary summarizeSegments(const std::vector<SegmentError>& segments, double length_m) {
  RelativeErrorSummary summary;
  double t_sum = 0.0, r_sum = 0.0;
  for (const SegmentError& s : segments) {
    if (length_m >= 0.0 && std::abs(s.length_m - length_m) > 1e-9) continue;
    t_sum += s.translation_ratio;
    r_sum += s.rotation_rad_per_m;
    ++summary.segments;
  }
  if (summary.segments == 0) return summary;
  const double n = static_cast<double>(summary.segments);
  summary.translation_percent = 100.0 * t_sum / n;
  summary.rotation_deg_per_100m = 100.0 * kDegPerRad * r_sum / n;
  return summary;
}

}  // namespace lcl::eval
