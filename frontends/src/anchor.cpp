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

/// Gauss-Newton from the average on the positions and rotations of the inliers, each
/// residual scaled by its tolerance. Samples spread along the drive fix the rotation through
/// their positions (1 m over 100 m is 0.01 rad) far better than SCR rotations do. Both
/// residuals live in the world frame, so this local fit perturbs T_world_odom on the left
/// (world side), unlike the factors' right perturbation; nothing outside sees its tangent.
SE3 fitAnchor(const std::vector<const AnchorSample*>& inliers, const AnchorParams& params) {
  SE3 T_world_odom = averageAnchor(inliers);
  const double w_t = 1.0 / (params.translation_tol_m * params.translation_tol_m);
  const double w_r = 1.0 / (params.rotation_tol_rad * params.rotation_tol_rad);
  constexpr int kMaxIterations = 10;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    // Perturbation R <- Exp(phi) R, t <- t + dt, in [phi; dt] order.
    Matrix6 H = Matrix6::Zero();
    Vector6 g = Vector6::Zero();
    for (const AnchorSample* s : inliers) {
      const Vector3 p_world = T_world_odom.rotation() * s->T_odom_body.translation();
      const Vector3 r_t = p_world + T_world_odom.translation() - s->T_world_body.translation();
      Eigen::Matrix<double, 3, 6> J_t;
      J_t << -SO3::hat(p_world), Matrix3::Identity();
      const Vector3 r_r = (T_world_odom.rotation() * s->T_odom_body.rotation() *
                           s->T_world_body.rotation().inverse())
                              .Log();
      Eigen::Matrix<double, 3, 6> J_r;
      J_r << SO3::leftJacobianInverse(r_r), Matrix3::Zero();
      H += w_t * J_t.transpose() * J_t + w_r * J_r.transpose() * J_r;
      g += w_t * J_t.transpose() * r_t + w_r * J_r.transpose() * r_r;
    }
    const Vector6 delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) break;
    T_world_odom = SE3(SO3::Exp(delta.head<3>()) * T_world_odom.rotation(),
                       T_world_odom.translation() + delta.tail<3>());
    if (delta.norm() < 1e-12) break;
  }
  return T_world_odom;
}

std::vector<const AnchorSample*> agreeing(const SE3& T_world_odom,
                                          const std::vector<AnchorSample>& samples,
                                          const AnchorParams& params) {
  std::vector<const AnchorSample*> inliers;
  for (const AnchorSample& sample : samples) {
    if (agrees(T_world_odom, sample, params)) inliers.push_back(&sample);
  }
  return inliers;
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
  SE3 T_best;
  for (const AnchorSample& proposal : samples) {
    const SE3 T_world_odom = proposal.T_world_body * proposal.T_odom_body.inverse();
    std::vector<const AnchorSample*> inliers = agreeing(T_world_odom, samples, params);
    if (inliers.size() > best.size()) {
      best = std::move(inliers);
      T_best = T_world_odom;
    }
  }
  const std::size_t needed = std::max<std::size_t>(params.min_inliers, samples.size() / 2 + 1);
  if (best.size() < needed) {
    result.message = "no consensus among " + std::to_string(samples.size()) +
                     " SCR samples: best proposal explains " + std::to_string(best.size()) +
                     ", need " + std::to_string(needed);
    return result;
  }
  // The fit may move a borderline sample in or out: fit again to those that agree with it,
  // until the set stays. A fit that too few samples agree with is not taken; the frame and
  // inliers before it (at first the winning proposal's) agree with each other and stand.
  constexpr int kMaxRounds = 5;
  for (int round = 0; round < kMaxRounds; ++round) {
    const SE3 T_fit = fitAnchor(best, params);
    std::vector<const AnchorSample*> inliers = agreeing(T_fit, samples, params);
    if (inliers.size() < needed) break;
    const bool stable = inliers == best;
    best = std::move(inliers);
    T_best = T_fit;
    if (stable) break;
  }
  result.T_world_odom = T_best;
  for (const AnchorSample* s : best) result.inlier_frames.push_back(s->frame);
  result.found = true;
  return result;
}

}  // namespace lcl::frontends
