#include "lcl/sim/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::sim {
namespace {

void requireSameSize(const Trajectory& estimate, const Trajectory& gt, const char* what) {
  if (gt.empty()) throw InvalidArgument(std::string(what) + ": empty ground truth");
  if (estimate.size() != gt.size()) {
    throw InvalidArgument(std::string(what) + ": estimate has " + std::to_string(estimate.size()) +
                          " poses, ground truth " + std::to_string(gt.size()));
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

}  // namespace

FrameErrors frameErrors(const Trajectory& estimate, const Trajectory& gt) {
  requireSameSize(estimate, gt, "frameErrors");
  FrameErrors errors;
  errors.translation_m.reserve(gt.size());
  errors.rotation_rad.reserve(gt.size());
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const SE3& T_est = estimate[k].T_ref_body;
    const SE3& T_gt = gt[k].T_ref_body;
    errors.translation_m.push_back((T_est.translation() - T_gt.translation()).norm());
    errors.rotation_rad.push_back(T_gt.rotation().between(T_est.rotation()).angle());
  }
  return errors;
}

ErrorStats summarize(const FrameErrors& errors, const std::vector<bool>* mask) {
  const std::size_t n = errors.translation_m.size();
  if (mask != nullptr && mask->size() != n) {
    throw InvalidArgument("summarize: mask has " + std::to_string(mask->size()) + " entries for " +
                          std::to_string(n) + " frames");
  }
  ErrorStats stats;
  std::vector<double> selected;
  double sum_t = 0.0, sum_t2 = 0.0, sum_r = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (mask != nullptr && !(*mask)[k]) continue;
    const double e = errors.translation_m[k];
    selected.push_back(e);
    sum_t += e;
    sum_t2 += e * e;
    sum_r += errors.rotation_rad[k];
    stats.max_translation_m = std::max(stats.max_translation_m, e);
  }
  stats.frames = selected.size();
  if (stats.frames == 0) return stats;
  const double count = static_cast<double>(stats.frames);
  stats.mean_translation_m = sum_t / count;
  stats.rmse_translation_m = std::sqrt(sum_t2 / count);
  stats.mean_rotation_rad = sum_r / count;
  stats.end_point_m = selected.back();
  stats.median_translation_m = median(std::move(selected));
  return stats;
}

ErrorStats anchoredErrors(const Trajectory& slam_odom, const Trajectory& gt) {
  requireSameSize(slam_odom, gt, "anchoredErrors");
  const SE3 T_world_odom = gt.front().T_ref_body;
  Trajectory in_world = slam_odom;
  for (StampedPose& p : in_world) p.T_ref_body = T_world_odom * p.T_ref_body;
  return summarize(frameErrors(in_world, gt));
}

std::vector<double> distanceTravelled(const Trajectory& trajectory) {
  std::vector<double> s(trajectory.size(), 0.0);
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    s[k] = s[k - 1] +
           (trajectory[k].T_ref_body.translation() - trajectory[k - 1].T_ref_body.translation())
               .norm();
  }
  return s;
}

Vector3 dominantRotationAxis(const Trajectory& trajectory) {
  if (trajectory.size() < 2) {
    throw InvalidArgument("dominantRotationAxis: need at least 2 poses, got " +
                          std::to_string(trajectory.size()));
  }
  // Sum of |omega_i| per body axis picks the axis; the signed sum along it picks the sign.
  Vector3 magnitude = Vector3::Zero();
  Vector3 signed_sum = Vector3::Zero();
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    const Vector3 omega =
        trajectory[k - 1].T_ref_body.rotation().between(trajectory[k].T_ref_body.rotation()).Log();
    magnitude += omega.cwiseAbs();
    signed_sum += omega;
  }
  if (magnitude.maxCoeff() <= 0.0) return Vector3::UnitZ();
  Eigen::Index axis = 0;
  magnitude.maxCoeff(&axis);
  Vector3 out = Vector3::Zero();
  out[axis] = signed_sum[axis] < 0.0 ? -1.0 : 1.0;
  return out;
}

Trajectory rebaseToIdentity(const Trajectory& trajectory) {
  if (trajectory.empty()) throw InvalidArgument("rebaseToIdentity: empty trajectory");
  const SE3 T_first_ref = trajectory.front().T_ref_body.inverse();
  Trajectory out = trajectory;
  for (StampedPose& p : out) p.T_ref_body = T_first_ref * p.T_ref_body;
  out.front().T_ref_body = SE3();
  return out;
}

}  // namespace lcl::sim
