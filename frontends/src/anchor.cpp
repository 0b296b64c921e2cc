#include "lcl/frontends/anchor.hpp"

#include <algorithm>
#include <cmath>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {
namespace {

bool agrees(const SE3& T_world_odom, const AnchorSample& sample, const AnchorParams& params) {
  const SE3 T_world_body_predicted = T_world_odom * sample.T_odom_body;
  const double distance =
      (T_world_body_predicted.translation() - sample.T_world_body.translation()).norm();
  const double angle =
      T_world_body_predicted.rotation().between(sample.T_world_body.rotation()).angle();
  return distance <= params.translation_tol_m && angle <= params.rotation_tol_rad;
}

/// Chordal mean of the rotations, then the mean translation under it.
SE3 averageAnchor(const std::vector<const AnchorSample*>& inliers) {
  Matrix3 sum_R = Matrix3::Zero();
  for (const AnchorSample* s : inliers) {
    sum_R += (s->T_world_body * s->T_odom_body.inverse()).rotation().matrix();
  }
  const SO3 R_world_odom = SO3::fromMatrix(sum_R);
  Vector3 sum_t = Vector3::Zero();
  for (const AnchorSample* s : inliers) {
    sum_t += s->T_world_body.translation() - R_world_odom * s->T_odom_body.translation();
  }
  return SE3(R_world_odom, sum_t / static_cast<double>(inliers.size()));
}

}  // namespace

void AnchorParams::validate() const {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (num_samples < 1) {
    throw InvalidArgument("anchor num_samples must be >= 1, got " + std::to_string(num_samples));
  }
  if (sample_spacing_frames < 1) {
    throw InvalidArgument("anchor sample_spacing_frames must be >= 1, got " +
                          std::to_string(sample_spacing_frames));
  }
  if (!positive(translation_tol_m)) {
    throw InvalidArgument("anchor translation_tol_m must be > 0, got " +
                          numberForMessage(translation_tol_m));
  }
  if (!positive(rotation_tol_rad)) {
    throw InvalidArgument("anchor rotation_tol_rad must be > 0, got " +
                          numberForMessage(rotation_tol_rad));
  }
  if (min_inliers < 1 || min_inliers > num_samples) {
    throw InvalidArgument("anchor min_inliers must be in [1, num_samples = " +
                          std::to_string(num_samples) + "], got " + std::to_string(min_inliers));
  }
}

AnchorResult estimateAnchor(const std::vector<AnchorSample>& samples, const AnchorParams& params) {
  params.validate();
  AnchorResult result;
  std::vector<const AnchorSample*> best;
  for (const AnchorSample& proposal : samples) {
    const SE3 T_world_odom = proposal.T_world_body * proposal.T_odom_body.inverse();
    std::vector<const AnchorSample*> inliers;
    for (const AnchorSample& sample : samples) {
      if (agrees(T_world_odom, sample, params)) inliers.push_back(&sample);
    }
    if (inliers.size() > best.size()) best = std::move(inliers);
  }
  const std::size_t needed = std::max<std::size_t>(params.min_inliers, samples.size() / 2 + 1);
  if (best.size() < needed) {
    result.message = "no consensus among " + std::to_string(samples.size()) +
                     " SCR samples: best proposal explains " + std::to_string(best.size()) +
                     ", need " + std::to_string(needed);
    return result;
  }
  result.T_world_odom = averageAnchor(best);
  // The average may shift a borderline sample out; keep those that agree with it.
  for (const AnchorSample* s : best) {
    if (agrees(result.T_world_odom, *s, params)) result.inlier_frames.push_back(s->frame);
  }
  result.found = true;
  return result;
}

}  // namespace lcl::frontends
