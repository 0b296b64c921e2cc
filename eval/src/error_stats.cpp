#include "lcl/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::eval {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;

void checkSameLength(const std::vector<SE3>& a, const std::vector<SE3>& b, const char* what) {
  if (a.size() != b.size()) {
    throw InvalidArgument(std::string(what) + ": " + std::to_string(a.size()) +
                          " estimated poses against " + std::to_string(b.size()) +
                          " ground-truth poses");
  }
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw InvalidArgument("percentile: q must be in [0, 1], got " + std::to_string(q));
  }
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(k, values.size() - 1)];
}

ErrorStats computeStats(std::vector<double> errors) {
  ErrorStats stats;
  stats.count = errors.size();
  if (errors.empty()) return stats;
  double sum = 0.0, sum_sq = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_sq += e * e;
    stats.max = std::max(stats.max, e);
  }
  const double n = static_cast<double>(errors.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_sq / n);
  const std::size_t mid = errors.size() / 2;
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(mid), errors.end());
  stats.median = errors[mid];
  if (errors.size() % 2 == 0) {
    const double lower =
        *std::max_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(mid));
    stats.median = 0.5 * (stats.median + lower);
  }
  return stats;
}

std::vector<double> translationErrors(const std::vector<SE3>& T_world_est,
                                      const std::vector<SE3>& T_world_gt) {
  checkSameLength(T_world_est, T_world_gt, "translationErrors");
  std::vector<double> errors(T_world_est.size());
  for (std::size_t k = 0; k < errors.size(); ++k) {
    errors[k] = (T_world_est[k].translation() - T_world_gt[k].translation()).norm();
  }
  return errors;
}

std::vector<double> rotationErrorsDeg(const std::vector<SE3>& T_world_est,
                                      const std::vector<SE3>& T_world_gt) {
  checkSameLength(T_world_est, T_world_gt, "rotationErrorsDeg");
  std::vector<double> errors(T_world_est.size());
  for (std::size_t k = 0; k < errors.size(); ++k) {
    errors[k] = T_world_gt[k].rotation().between(T_world_est[k].rotation()).angle() * kDegPerRad;
  }
  return errors;
}

}  // namespace lcl::eval
