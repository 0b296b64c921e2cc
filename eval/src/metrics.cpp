#include "lcl/eval/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::eval {
namespace {

struct PairedPoses {
  std::vector<SE3> T_world_est;
  std::vector<SE3> T_world_gt;
};

PairedPoses pair(const io::Trajectory& estimate, const io::Trajectory& ground_truth,
                 const MetricsParams& params) {
  PairedPoses paired;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (params.association == Association::kByIndex) {
    if (estimate.size() != ground_truth.size()) {
      throw InvalidArgument("pairing by index needs trajectories of the same length: estimate " +
                            std::to_string(estimate.size()) + ", ground truth " +
                            std::to_string(ground_truth.size()) + " poses");
    }
    for (std::size_t k = 0; k < estimate.size(); ++k) pairs.emplace_back(k, k);
  } else {
    pairs = io::associateByTime(io::timesOf(estimate), io::timesOf(ground_truth),
                                params.time_association);
  }
  if (pairs.empty()) {
    throw InvalidArgument("no estimated pose is within " +
                          numberForMessage(params.time_association.max_time_difference_s) +
                          " s of a ground-truth pose (check the time bases, or pair by index)");
  }
  for (const auto& [i, j] : pairs) {
    paired.T_world_est.push_back(estimate[i].T_world_body);
    paired.T_world_gt.push_back(ground_truth[j].T_world_body);
  }
  // A NaN would leave the mean NaN, the max and median quietly finite, and every KITTI segment
  // through it missing: the readers reject it, a trajectory built in code has to be checked here.
  const auto requireFinite = [](const io::Trajectory& trajectory, std::size_t k, const char* what) {
    const SE3& T = trajectory[k].T_world_body;
    if (!T.translation().allFinite() || !T.rotation().quaternion().coeffs().allFinite() ||
        !std::isfinite(trajectory[k].t)) {
      throw InvalidArgument(std::string(what) + " pose " + std::to_string(k) +
                            " is not finite (time " + numberForMessage(trajectory[k].t) + ")");
    }
  };
  for (std::size_t k = 0; k < estimate.size(); ++k) requireFinite(estimate, k, "estimated");
  for (std::size_t k = 0; k < ground_truth.size(); ++k)
    requireFinite(ground_truth, k, "ground-truth");
  return paired;
}

JsonObject statsJson(const ErrorStats& s) {
  JsonObject o;
  o.add("mean", s.mean).add("median", s.median).add("rmse", s.rmse).add("max", s.max);
  return o.add("count", s.count);
}

JsonObject relativeJson(const RelativeErrorSummary& s) {
  JsonObject o;
  o.add("translation_percent", s.translation_percent)
      .add("rotation_deg_per_100m", s.rotation_deg_per_100m);
  return o.add("segments", s.segments);
}

/// "0.794 %  0.618 deg/100m  (445 segments)", with n/a for the means without segments.
std::string relativeLine(const RelativeErrorSummary& r) {
  char buffer[128];
  if (r.segments == 0) {
    std::snprintf(buffer, sizeof(buffer),
                  "n/a (0 segments: the path is shorter than the shortest segment)");
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.3f %%  %.3f deg/100m  (%zu segments)",
                  r.translation_percent, r.rotation_deg_per_100m, r.segments);
  }
  return buffer;
}

}  // namespace

const char* toString(Association association) {
  return association == Association::kByTime ? "time" : "index";
}

Association parseAssociation(const std::string& name) {
  if (name == "time") return Association::kByTime;
  if (name == "index") return Association::kByIndex;
  throw InvalidArgument("unknown association '" + name + "' (expected time or index)");
}

void MetricsParams::validate() const {
  time_association.validate();
  relative.validate();
}

Metrics computeMetrics(const io::Trajectory& estimate, const io::Trajectory& ground_truth,
                       const MetricsParams& params) {
  params.validate();
  PairedPoses paired = pair(estimate, ground_truth, params);
  if (params.alignment == Alignment::kSe3 && paired.T_world_est.size() < 3) {
    throw InvalidArgument("se3 alignment needs at least 3 paired poses, got " +
                          std::to_string(paired.T_world_est.size()));
  }
  Metrics m;
  m.alignment = params.alignment;
  m.association = params.association;
  m.estimate_poses = estimate.size();
  m.ground_truth_poses = ground_truth.size();
  m.associated_poses = paired.T_world_est.size();
  m.T_gt_est = alignmentTransform(paired.T_world_est, paired.T_world_gt, params.alignment);
  for (SE3& T : paired.T_world_est) T = m.T_gt_est * T;

  m.ate_m = computeStats(translationErrors(paired.T_world_est, paired.T_world_gt));
  m.are_deg = computeStats(rotationErrorsDeg(paired.T_world_est, paired.T_world_gt));
  const std::vector<SegmentError> segments =
      kittiSegmentErrors(paired.T_world_est, paired.T_world_gt, params.relative);
  m.rpe_100m = summarizeSegments(segments, 100.0);
  m.rpe_100_800m = summarizeSegments(segments);
  m.end_point_error_m =
      (paired.T_world_est.back().translation() - paired.T_world_gt.back().translation()).norm();
  return m;
}

JsonObject toJson(const Metrics& m) {
  JsonObject o;
  o.add("alignment", toString(m.alignment));
  const Vector3& t = m.T_gt_est.translation();
  const Eigen::Quaterniond& q = m.T_gt_est.rotation().quaternion();
  o.add("T_gt_est", JsonObject()
                        .add("translation_m", std::vector<double>{t.x(), t.y(), t.z()})
                        .add("quaternion_xyzw", std::vector<double>{q.x(), q.y(), q.z(), q.w()}));
  o.add("association", toString(m.association));
  o.add("estimate_poses", m.estimate_poses).add("ground_truth_poses", m.ground_truth_poses);
  o.add("associated_poses", m.associated_poses);
  o.add("ate_m", statsJson(m.ate_m)).add("are_deg", statsJson(m.are_deg));
  o.add("rpe_100m", relativeJson(m.rpe_100m)).add("rpe_100_800m", relativeJson(m.rpe_100_800m));
  return o.add("end_point_error_m", m.end_point_error_m);
}

std::string formatMetrics(const Metrics& m) {
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                "poses: %zu estimated, %zu ground truth, %zu paired by %s; alignment: %s\n"
                "ATE (m):   mean %.3f  median %.3f  rmse %.3f  max %.3f\n"
                "ARE (deg): mean %.3f  median %.3f  rmse %.3f  max %.3f\n"
                "RPE 100 m:      %s\n"
                "RPE 100-800 m:  %s\n"
                "end point (m):  %.3f\n",
                m.estimate_poses, m.ground_truth_poses, m.associated_poses, toString(m.association),
                toString(m.alignment), m.ate_m.mean, m.ate_m.median, m.ate_m.rmse, m.ate_m.max,
                m.are_deg.mean, m.are_deg.median, m.are_deg.rmse, m.are_deg.max,
                relativeLine(m.rpe_100m).c_str(), relativeLine(m.rpe_100_800m).c_str(),
                m.end_point_error_m);
  return buffer;
}

}  // namespace lcl::eval
