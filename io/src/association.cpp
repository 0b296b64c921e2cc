#include "lcl/io/association.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::io {
namespace {

void checkSorted(const std::vector<double>& times, const char* name) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      throw InvalidArgument(std::string("associateByTime: ") + name + "[" + std::to_string(k) +
                            "] is not finite");
    }
    if (k > 0 && times[k] < times[k - 1]) {
      throw InvalidArgument(std::string("associateByTime: ") + name + " decreases at index " +
                            std::to_string(k));
    }
  }
}

}  // namespace

std::size_t nearestIndex(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return times.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - times.begin());
  if (t - times[hi - 1] > times[hi] - t) return hi;
  // The first of a repeated time, as from above (lower_bound).
  return static_cast<std::size_t>(std::lower_bound(times.begin(),
                                                   times.begin() + static_cast<std::ptrdiff_t>(hi),
                                                   times[hi - 1]) -
                                  times.begin());
}

void AssociationParams::validate() const {
  if (!(max_time_difference_s >= 0.0) || !std::isfinite(max_time_difference_s)) {
    throw InvalidArgument("AssociationParams::max_time_difference_s must be finite and >= 0, got " +
                          numberForMessage(max_time_difference_s));
  }
}

std::vector<std::pair<std::size_t, std::size_t>> associateByTime(const std::vector<double>& times_a,
                                                                 const std::vector<double>& times_b,
                                                                 const AssociationParams& params) {
  params.validate();
  checkSorted(times_a, "times_a");
  checkSorted(times_b, "times_b");
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (times_b.empty()) return pairs;
  double kept_difference = 0.0;
  for (std::size_t i = 0; i < times_a.size(); ++i) {
    const std::size_t j = nearestIndex(times_b, times_a[i]);
    const double difference = std::abs(times_a[i] - times_b[j]);
    if (difference > params.max_time_difference_s) continue;
    // Nearest neighbours of a sorted sequence are non-decreasing in i: a clash is always
    // with the last pair kept.
    if (!pairs.empty() && pairs.back().second == j) {
      if (difference < kept_difference) {
        pairs.back().first = i;
        kept_difference = difference;
      }
      continue;
    }
    pairs.emplace_back(i, j);
    kept_difference = difference;
  }
  return pairs;
}

}  // namespace lcl::io
