#include "lcl/frontends/scr_frames.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <utility>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

ScrFit toScrFit(const io::ScrFitStats& stats) {
  ScrFit fit;
  fit.inlier_ratio = std::max(stats.inlier_ratio, 1e-3);
  fit.inlier_rmse = stats.inlier_rmse;
  fit.num_points = static_cast<int>(stats.num_points);
  return fit;
}

std::vector<std::optional<ScrMeasurement>> scrByFrame(const io::Trajectory& slam,
                                                      const std::vector<io::ScrObservation>& scr,
                                                      const io::AssociationParams& association,
                                                      const std::string& scr_source) {
  std::vector<double> scr_times;
  scr_times.reserve(scr.size());
  for (const io::ScrObservation& observation : scr) scr_times.push_back(observation.t);
  const auto pairs = io::associateByTime(io::timesOf(slam), scr_times, association);
  if (pairs.empty() && !scr.empty() && !slam.empty()) {
    char detail[200];
    std::snprintf(detail, sizeof detail,
                  " s of a SLAM timestamp (SCR times %.6f..%.6f s, SLAM times %.6f..%.6f s)",
                  scr.front().t, scr.back().t, slam.front().t, slam.back().t);
    throw Error(scr_source + ": no SCR timestamp within " +
                numberForMessage(association.max_time_difference_s) + detail);
  }
  std::vector<std::optional<ScrMeasurement>> by_frame(slam.size());
  for (const auto& [frame, k] : pairs) {
    ScrMeasurement m{scr[k].T_world_body, std::nullopt};
    if (scr[k].fit) m.fit = toScrFit(*scr[k].fit);
    by_frame[frame] = m;
  }
  return by_frame;
}

ScrSource scrSourceOf(std::vector<std::optional<ScrMeasurement>> by_frame) {
  auto shared =
      std::make_shared<const std::vector<std::optional<ScrMeasurement>>>(std::move(by_frame));
  return [shared](std::size_t frame) {
    return frame < shared->size() ? (*shared)[frame] : std::nullopt;
  };
}

}  // namespace lcl::frontends
