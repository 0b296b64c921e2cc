#include "trajectory_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lcl/core/exceptions.hpp"

namespace lcl::apps {

LoadedTrajectory loadTrajectory(const std::string& path, const std::string& format,
                                const std::string& times, const std::string& option) {
  io::TrajectoryReadOptions options;
  options.format = io::parseTrajectoryFormat(format);
  options.kitti_times_path = times;
  LoadedTrajectory loaded;
  io::TrajectoryFormat format_read = options.format;
  loaded.poses = io::readTrajectory(path, options, &format_read);  // read once: pipes work
  if (!times.empty() && format_read != io::TrajectoryFormat::kKitti) {
    throw InvalidArgument(option + " applies to KITTI pose files only; '" + path + "' is " +
                          io::toString(format_read));
  }
  loaded.has_real_times = format_read != io::TrajectoryFormat::kKitti || !times.empty();
  return loaded;
}

namespace {

std::string timeSpan(const io::Trajectory& poses) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.6f..%.6f s", poses.front().t, poses.back().t);
  return text;
}

}  // namespace

PosesInSpan posesInSpan(const std::vector<double>& times, double begin, double end) {
  PosesInSpan result;
  for (const double t : times) result.inside += (t >= begin && t <= end) ? 1 : 0;
  const double span = times.empty() ? 0.0 : times.back() - times.front();
  const double covered = std::min(end, times.back()) - std::max(begin, times.front());
  result.expected = span > 0.0 && covered >= 0.0
                        ? static_cast<double>(times.size() - 1) * covered / span + 1.0
                        : static_cast<double>(result.inside);
  return result;
}

void requireTimeOverlap(const io::Trajectory& estimate, const std::string& estimate_path,
                        const io::Trajectory& ground_truth, const std::string& ground_truth_path,
                        const io::AssociationParams& params, const std::string& tolerance_option,
                        const std::string& command) {
  if (estimate.empty() || ground_truth.empty()) return;  // the readers reject empty files
  const std::size_t pairs =
      io::associateByTime(io::timesOf(estimate), io::timesOf(ground_truth), params).size();
  const std::string spans = " (its times " + timeSpan(ground_truth) + ", theirs " +
                            timeSpan(estimate) + "): are they stamped on the same time base? (" +
                            tolerance_option + " widens the tolerance)";
  if (pairs == 0) {
    throw InvalidArgument(ground_truth_path + ": no pose within " +
                          numberForMessage(params.max_time_difference_s) + " s of a pose of " +
                          estimate_path + spans);
  }
  const std::vector<double> estimate_times = io::timesOf(estimate);
  const std::vector<double> ground_truth_times = io::timesOf(ground_truth);
  const double tolerance = params.max_time_difference_s;
  const double begin = std::max(estimate_times.front(), ground_truth_times.front()) - tolerance;
  const double end = std::min(estimate_times.back(), ground_truth_times.back()) + tolerance;
  const PosesInSpan estimate_in = posesInSpan(estimate_times, begin, end);
  const PosesInSpan ground_truth_in = posesInSpan(ground_truth_times, begin, end);
  char shared[96];
  std::snprintf(shared, sizeof(shared), "%.6f..%.6f s", begin, end);
  std::string what;
  if (ground_truth_in.fewerThanHalfExpected() || estimate_in.fewerThanHalfExpected()) {
    const bool gt = ground_truth_in.fewerThanHalfExpected();
    const PosesInSpan& in = gt ? ground_truth_in : estimate_in;
    what = (gt ? ground_truth_path : estimate_path) + ": only " + std::to_string(in.inside) +
           " of its " + std::to_string(gt ? ground_truth.size() : estimate.size()) +
           " poses lie in the time span it shares with " +
           (gt ? estimate_path : ground_truth_path) + " (" + shared +
           "), where its rate puts about " +
           std::to_string(static_cast<long long>(std::lround(in.expected)));
  } else if (2 * pairs < std::min(estimate_in.inside, ground_truth_in.inside)) {
    what = ground_truth_path + ": only " + std::to_string(pairs) + " poses pair with " +
           estimate_path + " in the time span both cover (" + shared + "), where the sparser of " +
           "the two has " + std::to_string(std::min(estimate_in.inside, ground_truth_in.inside));
  } else {
    return;
  }
  std::fprintf(stderr, "lcl %s: %s%s\n", command.c_str(), what.c_str(), spans.c_str());
}

}  // namespace lcl::apps
