#pragma once
/// @file association.hpp
/// Pairing two timestamped sequences (e.g. an estimate and its ground truth, or SLAM frames and
/// SCR poses) by time, never by row index: rows of different files need not be the same frames.

#include <cstddef>
#include <utility>
#include <vector>

namespace lcl::io {

struct AssociationParams {
  /// Largest accepted |t_a - t_b| (s) for a pair.
  double max_time_difference_s = 0.02;

  /// Throws InvalidArgument unless max_time_difference_s is finite and >= 0.
  void validate() const;
};

/// Index of the element of `times` (non-empty, non-decreasing, s) nearest to `t`; of a time
/// given twice, the first copy.
std::size_t nearestIndex(const std::vector<double>& times, double t);

/// Index pairs `(i, j)` of `times_a[i]` and `times_b[j]` (both non-decreasing, s):
/// each i is paired with its nearest j if within the tolerance; when several i pick the same j,
/// only the nearest keeps it. The result is unique in i and in j and strictly increasing in
/// both (monotone). Throws InvalidArgument if a sequence decreases or is not finite.
std::vector<std::pair<std::size_t, std::size_t>> associateByTime(
    const std::vector<double>& times_a, const std::vector<double>& times_b,
    const AssociationParams& params = {});

}  // namespace lcl::io
