// The named SCR error profiles. The numbers are calibrated so that the realised mean errors on
// the real trajectories of ../shared/data match the papers' figures; docs/synth.md records the
// measured values and the command that measures them.
#include <string>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/scr_error_model.hpp"

namespace lcl::sim {

ScrErrorParams sglocProfile() {
  // SGLoc on NCLT (paper Table 1): 1.706 m / 4.018 deg mean. About 0.5 m / 3.6 deg comes from
  // the correlated and white error of normal frames; the 6 % of frames in bursts, each a wrong
  // place 5-50 m away, bring the rest.
  ScrErrorParams p;
  p.horizontal_sigma_m = 0.4;
  p.vertical_sigma_m = 0.15;
  p.yaw_sigma_rad = 0.052;
  p.tilt_sigma_rad = 0.025;
  p.correlation_length_m = 20.0;
  p.white_translation_sigma_m = 0.1;
  p.white_rotation_sigma_rad = 0.01;
  p.burst_fraction = 0.06;
  p.burst_min_frames = 2;
  p.burst_max_frames = 20;
  p.burst_offset_min_m = 5.0;
  p.burst_offset_max_m = 50.0;
  p.burst_yaw_min_rad = 0.05;
  p.burst_yaw_max_rad = 0.6;
  p.burst_flip_probability = 0.0;
  return p;
}

ScrErrorParams lightlocCrossProfile() {
  // LightLoc trained on Ouster scans, tested on Aeva scans of HeLiPR DCC (paper Table 6):
  // 12.78 m / 10.12 deg mean, with many trajectory-deviating outliers. Modelled as 45 % of the
  // frames in long bursts (100-600 frames) of self-consistent wrong places, and a normal-frame
  // error several times SGLoc's.
  ScrErrorParams p;
  p.horizontal_sigma_m = 1.2;
  p.vertical_sigma_m = 0.4;
  p.yaw_sigma_rad = 0.11;
  p.tilt_sigma_rad = 0.03;
  p.correlation_length_m = 40.0;
  p.white_translation_sigma_m = 0.3;
  p.white_rotation_sigma_rad = 0.02;
  p.burst_fraction = 0.45;
  p.burst_min_frames = 100;
  p.burst_max_frames = 600;
  p.burst_offset_min_m = 5.0;
  p.burst_offset_max_m = 27.0;
  p.burst_yaw_min_rad = 0.08;
  p.burst_yaw_max_rad = 0.6;
  p.burst_flip_probability = 0.0;
  p.fit.ratio_at_zero_error = 0.7;
  p.fit.burst_ratio_mean = 0.65;
  return p;
}

std::vector<std::string> scrProfileNames() { return {"sgloc", "lightloc-cross"}; }

ScrErrorParams scrProfile(const std::string& name) {
  if (name == "sgloc") return sglocProfile();
  if (name == "lightloc-cross") return lightlocCrossProfile();
  throw InvalidArgument("unknown SCR error profile '" + name +
                        "' (expected sgloc or lightloc-cross)");
}

}  // namespace lcl::sim
