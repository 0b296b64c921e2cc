#pragma once
/// @file filters.hpp
/// Filters reject candidate SCR poses (paper sections 3.1 and 3.3, and a Mahalanobis gate
/// beyond the paper). A filter is asked about candidate frame i when
/// `frames.newest() >= i + delay()`; centred windows are clipped at the stream ends.
///
/// Window conventions: a window of length l around frame i spans i - h .. i + h with
/// h = floor((l - 1) / 2), as in the paper's eq. (1).

#include <cstddef>
#include <string>

#include "lcl/frontends/strategies/frame_access.hpp"

namespace lcl::frontends {

/// What a filter concluded: `accepted`, and the test statistics it compared, for logs.
struct FilterVerdict {
  bool accepted = false;
  /// Translation statistic (m) or, for the Mahalanobis gate, the squared distance.
  double translation_stat = 0.0;
  /// Rotation statistic (rad); unused (0) by the Mahalanobis gate.
  double rotation_stat = 0.0;
};

class Filter {
 public:
  virtual ~Filter() = default;
  /// Future frames needed before candidate i can be checked.
  virtual std::size_t delay() const = 0;
  /// check() reads the SCR poses of the frames within this many of the candidate: under a
  /// query budget the strategy selects a candidate only if that whole window is affordable.
  virtual std::size_t scrHalfWindow() const { return 0; }
  /// Checks `scr`, the SCR pose of frame i.
  virtual FilterVerdict check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) = 0;
  /// Told the strategy's final decision about every frame this filter passed (accepted: every
  /// filter passed it). Filters with memory of past outcomes override it.
  virtual void observe(std::size_t /*frame*/, bool /*accepted*/) {}
  virtual std::string name() const = 0;
};

/// Window length and thresholds shared by the two window filters (paper: 1.0 m, 0.1 rad).
struct WindowFilterParams {
  int window_len = 11;
  double translation_thresh_m = 1.0;
  double rotation_thresh_rad = 0.1;
  /// WindowMeanFilter only (0 = the paper's fixed thresholds): each threshold grows by this
  /// many marginal sigmas of the centre frame's estimate (RMS position sigma, m; RMS rotation
  /// sigma, rad), since between sparse priors the fused estimate drifts by more than 1 m.
  double uncertainty_scale = 0.0;
  /// MotionConsistencyFilter only (0 = the paper: never): when the RMS position error of the
  /// frame's marginal (positionSigma) exceeds this (m), the test is skipped and the pose goes on
  /// to the Mahalanobis gate. The test picks the best poses while the estimate is confident;
  /// read literally it can reject SGLoc-like poses for hundreds of frames, and a gated pose is
  /// then worth more than none.
  double bypass_sigma_m = 0.0;
  /// Throws InvalidArgument naming the parameter and value (window_len >= 1, thresholds > 0,
  /// scale and bypass >= 0).
  void validate() const;
};

/// Section 3.1, read literally. Over the window neighbours k of frame i that have an SCR pose:
///   diff_SCR  = (sum_k ||t_SCR(i) - t_SCR(k)||,   sum_k angle(R_SCR(i)^T R_SCR(k)))
///   diff_SLAM = (sum_k ||t_SLAM(i) - t_SLAM(k)||, sum_k angle(R_SLAM(i)^T R_SLAM(k)))
/// and frame i passes when both components of |diff_SCR - diff_SLAM| are within the
/// thresholds. The SCR pose of every neighbour is queried (this filter is for dense input).
/// A frame without neighbours passes. docs/strategies.md gives the pass rate on real data.
/// With `bypass_sigma_m` > 0, frames whose estimate is that uncertain pass untested.
class MotionConsistencyFilter final : public Filter {
 public:
  explicit MotionConsistencyFilter(const WindowFilterParams& params);
  std::size_t delay() const override { return half_window_; }
  std::size_t scrHalfWindow() const override { return half_window_; }
  FilterVerdict check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) override;
  std::string name() const override { return "motion_consistency"; }

 private:
  WindowFilterParams params_;
  std::size_t half_window_;
};

/// Section 3.3: the mean SCR pose over the window against the mean of the current fused
/// estimate over the same frames (both in the world frame). Translation: distance of the
/// mean positions; rotation: norm of the mean of `Log(R_SCR(k) R_est(k)^T)` (rad). Queries the
/// SCR pose of every window frame. With `uncertainty_scale` > 0 the thresholds are widened by
/// that many marginal sigmas of frame i (see WindowFilterParams).
class WindowMeanFilter final : public Filter {
 public:
  explicit WindowMeanFilter(const WindowFilterParams& params);
  std::size_t delay() const override { return half_window_; }
  std::size_t scrHalfWindow() const override { return half_window_; }
  FilterVerdict check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) override;
  std::string name() const override { return "window_mean"; }

 private:
  WindowFilterParams params_;
  std::size_t half_window_;
};

struct MahalanobisGateParams {
  /// Chi-square quantile of the test (6 dof). 0.999 gives a threshold of 22.46.
  double quantile = 0.999;
  /// Throws InvalidArgument unless 0 < quantile < 1.
  void validate() const;
};

/// Beyond the paper: `d² = rᵀ (Σ_est + Σ_SCR)^-1 r` with `r = Log(T_est^-1 T_SCR)`, the SCR pose
/// against the smoother's estimate of frame i (Σ_est its marginal, Σ_SCR the covariance the
/// prior would get); passes when d² <= chi2_6^-1(quantile).
class MahalanobisGate final : public Filter {
 public:
  explicit MahalanobisGate(const MahalanobisGateParams& params);
  std::size_t delay() const override { return 0; }
  FilterVerdict check(FrameAccess& frames, std::size_t i, const ScrMeasurement& scr) override;
  std::string name() const override { return "mahalanobis_gate"; }
  /// The d² threshold.
  double threshold() const { return threshold_; }

 private:
  double threshold_;
};

/// Squared Mahalanobis distance of `r` under `covariance` (6x6 SPD); throws NumericalError if
/// the covariance is not positive definite.
double mahalanobisSquared(const Vector6& r, const Matrix6& covariance);

/// Inverse CDF of the chi-square distribution with 6 degrees of freedom; 0 < p < 1.
double chiSquare6Quantile(double p);

}  // namespace lcl::frontends
