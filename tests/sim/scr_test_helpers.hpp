#pragma once
// Statistics helpers shared by the SCR simulator tests.

#include <cmath>
#include <vector>

#include "lcl/sim/scr_error_model.hpp"

namespace lcl::sim::testing {

inline double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

/// Maximal runs [begin, end) of consecutive burst frames.
inline std::vector<std::pair<std::size_t, std::size_t>> burstRuns(const ScrSimResult& r) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    if (!r.frames[k].in_burst) continue;
    if (runs.empty() || runs.back().second != k) runs.push_back({k, k});
    runs.back().second = k + 1;
  }
  return runs;
}

}  // namespace lcl::sim::testing
