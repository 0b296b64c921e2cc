#pragma once
// A synthetic frame stream with known answers for the strategy tests: ground-truth poses, a
// SLAM view of them (odometry frame = world frame moved by T_odom_world), SCR poses with
// chosen errors, and an "estimate" that is the ground truth with a fixed marginal.

#include <cstddef>
#include <optional>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/strategies/frame_access.hpp"

namespace lcl::frontends::testing {

class SyntheticStream final : public FrameAccess {
 public:
  /// A drive along x at `step_m` per frame, turning by `yaw_rate[i]` at frame i.
  static std::vector<SE3> drive(std::size_t n, double step_m, const std::vector<double>& yaw_rate) {
    std::vector<SE3> poses;
    SE3 T;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) {
        Vector6 xi;
        xi << 0, 0, i < yaw_rate.size() ? yaw_rate[i] : 0.0, step_m, 0, 0;
        T = T * SE3::Exp(xi);
      }
      poses.push_back(T);
    }
    return poses;
  }

  explicit SyntheticStream(std::vector<SE3> T_world_body, SE3 T_odom_world = SE3())
      : gt_(std::move(T_world_body)), newest_(gt_.size() - 1) {
    for (const SE3& T : gt_) slam_.push_back(T_odom_world * T);
    scr_.assign(gt_.size(), ScrMeasurement{});
    for (std::size_t i = 0; i < gt_.size(); ++i) scr_[i]->T_world_body = gt_[i];
    queried_.assign(gt_.size(), false);
  }

  /// Replaces the SCR pose of frame i by the ground truth moved by `error` (right tangent).
  void setScrError(std::size_t i, const Vector6& error) {
    scr_[i] = ScrMeasurement{gt_[i] * SE3::Exp(error), std::nullopt};
  }
  void dropScr(std::size_t i) { scr_[i].reset(); }
  void setNewest(std::size_t i) { newest_ = i; }
  void setMarginal(const Matrix6& covariance) { marginal_ = covariance; }
  void setScrCovariance(const Matrix6& covariance) { scr_covariance_ = covariance; }
  /// From now on frames not queried yet are affordable only while at most `max_queries` frames
  /// would have been queried with them.
  void setQueryBudget(std::size_t max_queries) { max_queries_ = max_queries; }
  /// The pipeline's budget instead: at most `fraction` of the frames up to the newest.
  void setQueryFraction(double fraction) { query_fraction_ = fraction; }
  std::size_t queries() const {
    std::size_t n = 0;
    for (bool q : queried_) n += q;
    return n;
  }

  std::size_t newest() const override { return newest_; }
  const SE3& slamPose(std::size_t i) const override { return slam_.at(check(i)); }
  const std::optional<ScrMeasurement>& scr(std::size_t i) override {
    queried_.at(check(i)) = true;
    return scr_[i];
  }
  bool scrAffordable(std::size_t first, std::size_t last) const override {
    std::size_t needed = 0;
    for (std::size_t k = first; k <= last; ++k) needed += queried_.at(check(k)) ? 0 : 1;
    if (needed == 0) return true;
    if (query_fraction_ > 0.0) {
      return static_cast<double>(queries() + needed) <=
             query_fraction_ * static_cast<double>(newest_ + 1) + 1e-9;
    }
    return queries() + needed <= max_queries_;
  }
  SE3 estimate(std::size_t i) const override { return gt_.at(check(i)); }
  Matrix6 marginalCovariance(std::size_t i) const override {
    check(i);
    return marginal_;
  }
  Matrix6 scrCovariance(const ScrMeasurement& /*scr*/) const override { return scr_covariance_; }

 private:
  std::size_t check(std::size_t i) const {
    if (i > newest_) throw InvalidArgument("frame beyond newest");
    return i;
  }

  std::vector<SE3> gt_;
  std::vector<SE3> slam_;
  std::vector<std::optional<ScrMeasurement>> scr_;
  std::vector<bool> queried_;
  std::size_t newest_;
  std::size_t max_queries_ = static_cast<std::size_t>(-1);
  double query_fraction_ = 0.0;
  Matrix6 marginal_ = Matrix6::Identity() * 0.01;
  Matrix6 scr_covariance_ = Matrix6::Identity() * 0.01;
};

}  // namespace lcl::frontends::testing
