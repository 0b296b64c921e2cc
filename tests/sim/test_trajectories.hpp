#pragma once
// Synthetic ground-truth trajectories for the sim tests: a city-block drive (straight runs of
// 1 m steps, 90-degree turns spread over 20 frames, gentle slopes) and a straight line.

#include <cmath>

#include "lcl/sim/stamped_pose.hpp"

namespace lcl::sim::testing {

/// `frames` poses, body x forward and z up (yaw about +z), 10 Hz. Every `block` frames the
/// vehicle turns by 90 degrees (three lefts for each right); frames in [stop_begin, stop_end)
/// stand still.
inline Trajectory cityDrive(std::size_t frames, std::size_t block = 150, std::size_t stop_begin = 0,
                            std::size_t stop_end = 0) {
  constexpr int kTurnFrames = 20;
  Trajectory gt(frames);
  for (std::size_t k = 1; k < frames; ++k) {
    const bool stopped = k >= stop_begin && k < stop_end;
    const std::size_t phase = k % block;
    const std::size_t turn_index = k / block;
    double yaw_step = 0.0;
    if (!stopped && phase < kTurnFrames) {
      const double sign = turn_index % 4 == 3 ? -1.0 : 1.0;
      yaw_step = sign * (M_PI / 2.0) / kTurnFrames;
    }
    const double step = stopped ? 0.0 : 1.0;
    const double climb = 0.02 * std::sin(static_cast<double>(k) / 200.0) * step;
    const SE3 T_prev_curr(SO3::Exp(Vector3(0.0, 0.0, yaw_step)), Vector3(step, 0.0, climb));
    gt[k].t = 0.1 * static_cast<double>(k);
    gt[k].T_ref_body = gt[k - 1].T_ref_body * T_prev_curr;
  }
  return gt;
}

/// `frames` poses along the body x axis, `step_m` apart, 10 Hz.
inline Trajectory straightLine(std::size_t frames, double step_m = 1.0) {
  Trajectory gt(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    gt[k].t = 0.1 * static_cast<double>(k);
    gt[k].T_ref_body = SE3(SO3(), Vector3(step_m * static_cast<double>(k), 0.0, 0.0));
  }
  return gt;
}

}  // namespace lcl::sim::testing
