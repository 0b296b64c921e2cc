#pragma once
/// @file error_stats.hpp
/// Summary statistics of per-frame errors, and the per-frame absolute errors themselves:
/// translation `||t_est - t_gt||` (m) and rotation angle of `R_gt^T R_est` (deg).

#include <cstddef>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::eval {

/// Statistics of a set of non-negative errors (the unit of the errors).
struct ErrorStats {
  double mean = 0.0;
  double median = 0.0;
  double rmse = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

/// Statistics of `errors`; all zero (count 0) if empty. The median of an even count is the mean
/// of the two middle values.
ErrorStats computeStats(std::vector<double> errors);

/// The q-quantile of `values` (0 <= q <= 1) by the nearest rank `round(q (n - 1))` of the
/// sorted values; 0 if empty. Throws InvalidArgument for q outside [0, 1]. Used for per-frame
/// and per-update time percentiles (finite values).
double percentile(std::vector<double> values, double q);

/// `||t_est[k] - t_gt[k]||` (m) per pair; throws InvalidArgument if the lengths differ.
std::vector<double> translationErrors(const std::vector<SE3>& T_world_est,
                                      const std::vector<SE3>& T_world_gt);

/// Rotation angle of `R_gt[k]^T R_est[k]` (deg) per pair; throws InvalidArgument if the
/// lengths differ.
std::vector<double> rotationErrorsDeg(const std::vector<SE3>& T_world_est,
                                      const std::vector<SE3>& T_world_gt);

}  // namespace lcl::eval
