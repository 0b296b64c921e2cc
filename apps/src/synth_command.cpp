// `lcl synth`: a fusion case made from a ground-truth trajectory (docs/synth.md).
//
//   1. read the ground truth and, if given, a real odometry estimate of the same run; cut both
//      to --frames;
//   2. SLAM: the real odometry re-based to the identity, or synthetic drift of the ground truth;
//   3. SCR: the ground truth with the errors of the chosen profile, and fit statistics;
//   4. measure the realised errors, write gt.tum, slam.tum, scr.tum and case.yaml (all four
//      or none) and print the errors.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/output_files.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"
#include "lcl/sim/drift_model.hpp"
#include "lcl/sim/scr_error_model.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "trajectory_input.hpp"

namespace lcl::apps {
namespace {

constexpr double kDeg = 180.0 / kPi;
/// Mixed into --seed for the drift generator, so SLAM and SCR noise are independent.
constexpr std::uint64_t kDriftSeedSalt = 0x9E3779B97F4A7C15ULL;

struct SynthOptions {
  std::string gt;
  std::string gt_format = "auto";
  std::string times;  // KITTI times file for the ground truth and odometry
  std::string odometry;
  std::string odometry_format = "auto";
  std::string profile;
  std::uint64_t seed = 1;
  std::string frames;  // "a:b", half-open; empty = all
  std::string out;
  bool compact = false;
};

struct FrameRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// Parses "a:b" (either side may be empty) against `size` poses.
FrameRange parseFrames(const std::string& text, std::size_t size) {
  FrameRange range{0, size};
  if (text.empty()) return range;
  const std::size_t colon = text.find(':');
  auto number = [&](const std::string& part, std::size_t fallback) -> std::size_t {
    if (part.empty()) return fallback;
    std::size_t used = 0;
    const unsigned long long value = std::stoull(part, &used);
    if (used != part.size()) throw std::invalid_argument(part);
    return static_cast<std::size_t>(value);
  };
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    range.begin = number(text.substr(0, colon), 0);
    range.end = number(text.substr(colon + 1), size);
  } catch (const std::exception&) {
    throw InvalidArgument("--frames '" + text + "': expected a:b with non-negative integers");
  }
  if (range.begin >= range.end || range.end > size) {
    throw InvalidArgument("--frames '" + text + "': empty or beyond the " + std::to_string(size) +
                          " poses of the ground truth");
  }
  return range;
}

sim::Trajectory readAll(const std::string& path, const std::string& format,
                        const std::string& times) {
  sim::Trajectory out;
  for (const io::StampedPose& p : loadTrajectory(path, format, times, "--times").poses) {
    out.push_back({p.t, p.T_world_body});
  }
  return out;
}

sim::Trajectory slice(const sim::Trajectory& all, const FrameRange& range,
                      const std::string& path) {
  if (range.end > all.size()) {
    throw InvalidArgument(path + ": has " + std::to_string(all.size()) + " poses, need " +
                          std::to_string(range.end) + " (the same frames as the ground truth)");
  }
  return sim::Trajectory(all.begin() + static_cast<std::ptrdiff_t>(range.begin),
                         all.begin() + static_cast<std::ptrdiff_t>(range.end));
}

// Compact TUM line body, `t tx ty tz qx qy qz qw`: 6-decimal time, mm, 7-decimal quaternion.
void writeCompactTumLine(std::ostream& os, double t, const SE3& T) {
  const Vector3& p = T.translation();
  const Eigen::Quaterniond q = T.quaternion();
  char line[160];
  std::snprintf(line, sizeof(line), "%.6f %.3f %.3f %.3f %.7f %.7f %.7f %.7f", t, p.x(), p.y(),
                p.z(), q.x(), q.y(), q.z(), q.w());
  os << line;
}

void writeTum(const std::string& path, const sim::Trajectory& trajectory, bool compact) {
  if (!compact) {
    io::Trajectory poses;
    poses.reserve(trajectory.size());
    for (const sim::StampedPose& p : trajectory) poses.push_back({p.t, p.T_ref_body});
    io::writeTrajectory(path, poses, io::TrajectoryFormat::kTum);
    return;
  }
  io::writeFileAtomically(path, [&](std::ostream& os) {
    for (const sim::StampedPose& p : trajectory) {
      writeCompactTumLine(os, p.t, p.T_ref_body);
      os << '\n';
    }
  });
}

void writeScr(const std::string& path, const sim::ScrSimResult& scr, bool compact) {
  if (!compact) {
    std::vector<io::ScrObservation> observations;
    for (const sim::ScrFrame& f : scr.frames) {
      observations.push_back({f.t, f.T_world_body,
                              io::ScrFitStats{f.inlier_ratio, f.inlier_rmse_m,
                                              static_cast<std::size_t>(f.num_points)}});
    }
    io::writeScrPoses(path, observations);
    return;
  }
  io::writeFileAtomically(path, [&](std::ostream& os) {
    for (const sim::ScrFrame& f : scr.frames) {
      writeCompactTumLine(os, f.t, f.T_world_body);
      char fit[64];
      std::snprintf(fit, sizeof(fit), " %.4f %.4f %d\n", f.inlier_ratio, f.inlier_rmse_m,
                    f.num_points);
      os << fit;
    }
  });
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text)
    out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

struct CaseErrors {
  sim::ErrorStats scr;
  sim::ErrorStats scr_normal;  // frames outside bursts
  sim::ErrorStats slam;        // first pose anchored
  double length_m = 0.0;
  std::size_t burst_frames = 0, burst_count = 0;
};

void writeErrors(std::ostream& os, const char* name, const sim::ErrorStats& e) {
  os << "  " << name << ": {ate_m: " << e.mean_translation_m
     << ", median_m: " << e.median_translation_m << ", rmse_m: " << e.rmse_translation_m
     << ", max_m: " << e.max_translation_m << ", are_deg: " << e.mean_rotation_rad * kDeg
     << ", end_point_m: " << e.end_point_m << "}\n";
}

void writeCaseYaml(const std::string& path, const SynthOptions& o, const FrameRange& range,
                   const sim::DriftParams& drift, const sim::ScrErrorParams& scr,
                   const CaseErrors& e) {
  io::writeFileAtomically(path, [&](std::ostream& os) {
    os.precision(6);
    os << "# Made by `lcl synth` (docs/synth.md). Files: gt.tum (ground truth, world frame),\n"
       << "# slam.tum (odometry frame, first pose identity), scr.tum (world frame + fit).\n";
    os << "ground_truth: " << quoted(o.gt) << "\nground_truth_format: " << o.gt_format << "\n";
    if (!o.times.empty()) os << "times: " << quoted(o.times) << "\n";
    os << "frames: {begin: " << range.begin << ", end: " << range.end
       << ", count: " << range.end - range.begin << "}\n";
    os << "length_m: " << e.length_m << "\n";
    if (o.odometry.empty()) {
      os << "slam: {source: synthetic_drift, seed: " << drift.seed
         << ", scale_bias: " << drift.scale_bias
         << ", scale_walk_per_sqrt_m: " << drift.scale_walk_per_sqrt_m
         << ", yaw_bias_rad_per_m: " << drift.yaw_bias_rad_per_m
         << ", yaw_walk_rad_per_m_per_sqrt_m: " << drift.yaw_walk_rad_per_m_per_sqrt_m
         << ", translation_noise_m_per_sqrt_m: " << drift.translation_noise_m_per_sqrt_m
         << ", rotation_noise_rad_per_sqrt_m: " << drift.rotation_noise_rad_per_sqrt_m << "}\n";
    } else {
      os << "slam: {source: real_odometry_rebased, file: " << quoted(o.odometry)
         << ", format: " << o.odometry_format << "}\n";
    }
    os << "scr: {profile: " << o.profile << ", seed: " << scr.seed
       << ", burst_fraction: " << scr.burst_fraction << ", bursts: " << e.burst_count
       << ", burst_frames: " << e.burst_frames << "}\n";
    os << "yaw_axis_body: [" << scr.yaw_axis_body.x() << ", " << scr.yaw_axis_body.y() << ", "
       << scr.yaw_axis_body.z() << "]\n";
    os << "realised_errors:\n";
    writeErrors(os, "scr", e.scr);
    writeErrors(os, "scr_outside_bursts", e.scr_normal);
    writeErrors(os, "slam_anchored", e.slam);
  });
}

void runSynth(const SynthOptions& o) {
  // Step 1: inputs.
  const sim::Trajectory gt_all = readAll(o.gt, o.gt_format, o.times);
  const FrameRange range = parseFrames(o.frames, gt_all.size());
  const sim::Trajectory gt = slice(gt_all, range, o.gt);
  const Vector3 yaw_axis = gt.size() >= 2 ? sim::dominantRotationAxis(gt) : Vector3::UnitZ();

  // Step 2: SLAM.
  sim::DriftParams drift;
  drift.seed = o.seed ^ kDriftSeedSalt;
  drift.yaw_axis_body = yaw_axis;
  sim::Trajectory slam;
  if (o.odometry.empty()) {
    slam = sim::simulateDrift(gt, drift);
  } else {
    const sim::Trajectory odometry = readAll(o.odometry, o.odometry_format, o.times);
    if (odometry.size() != gt_all.size()) {
      throw InvalidArgument(o.odometry + ": " + std::to_string(odometry.size()) +
                            " poses, the ground truth has " + std::to_string(gt_all.size()) +
                            " (one odometry pose per ground-truth frame is expected)");
    }
    slam = sim::rebaseToIdentity(slice(odometry, range, o.odometry));
    for (std::size_t k = 0; k < slam.size(); ++k) slam[k].t = gt[k].t;
  }

  // Step 3: SCR.
  sim::ScrErrorParams scr_params = sim::scrProfile(o.profile);
  scr_params.seed = o.seed;
  scr_params.yaw_axis_body = yaw_axis;
  const sim::ScrSimResult scr = sim::simulateScr(gt, scr_params);

  // Step 4: errors and files.
  CaseErrors errors;
  const sim::FrameErrors scr_errors = sim::frameErrors(sim::toTrajectory(scr), gt);
  std::vector<bool> normal(scr.frames.size());
  for (std::size_t k = 0; k < normal.size(); ++k) normal[k] = !scr.frames[k].in_burst;
  errors.scr = sim::summarize(scr_errors);
  errors.scr_normal = sim::summarize(scr_errors, &normal);
  errors.slam = sim::anchoredErrors(slam, gt);
  errors.length_m = sim::distanceTravelled(gt).back();
  errors.burst_frames = scr.burst_frames;
  errors.burst_count = scr.burst_count;

  io::OutputDirectory out_dir(o.out);
  const std::filesystem::path dir(o.out);
  io::OutputFiles outputs;  // all four files or none
  outputs.write((dir / "gt.tum").string(),
                [&](const std::string& path) { writeTum(path, gt, o.compact); });
  outputs.write((dir / "slam.tum").string(),
                [&](const std::string& path) { writeTum(path, slam, o.compact); });
  outputs.write((dir / "scr.tum").string(),
                [&](const std::string& path) { writeScr(path, scr, o.compact); });
  outputs.write((dir / "case.yaml").string(), [&](const std::string& path) {
    writeCaseYaml(path, o, range, drift, scr_params, errors);
  });
  outputs.commit();
  out_dir.keep();

  std::printf("frames %zu (%zu:%zu), length %.1f m\n", gt.size(), range.begin, range.end,
              errors.length_m);
  std::printf(
      "scr  (%s, seed %llu): ATE %.3f m  ARE %.3f deg  median %.3f m  bursts %zu "
      "(%zu frames, %.1f %%)\n",
      o.profile.c_str(), static_cast<unsigned long long>(o.seed), errors.scr.mean_translation_m,
      errors.scr.mean_rotation_rad * kDeg, errors.scr.median_translation_m, scr.burst_count,
      scr.burst_frames,
      100.0 * static_cast<double>(scr.burst_frames) / static_cast<double>(gt.size()));
  std::printf("slam (%s): anchored ATE %.3f m  ARE %.3f deg  end point %.3f m\n",
              o.odometry.empty() ? "synthetic drift" : "real odometry",
              errors.slam.mean_translation_m, errors.slam.mean_rotation_rad * kDeg,
              errors.slam.end_point_m);
}

}  // namespace

void addSynthCommand(CLI::App& app) {
  auto options = std::make_shared<SynthOptions>();
  CLI::App* command =
      app.add_subcommand("synth", "Make a fusion case (gt, slam, scr) from a ground truth");
  command->add_option("--gt", options->gt, "ground-truth trajectory")->required();
  command->add_option("--gt-format", options->gt_format, "auto, tum, kitti, nclt or helipr")
      ->check(CLI::IsMember({"auto", "tum", "kitti", "nclt", "helipr"}));
  command->add_option("--times", options->times, "KITTI times file (for --gt and --odometry)");
  command->add_option("--odometry", options->odometry,
                      "real odometry of the same run (same frames); default: synthetic drift");
  command
      ->add_option("--odometry-format", options->odometry_format,
                   "auto, tum, kitti, nclt or helipr")
      ->check(CLI::IsMember({"auto", "tum", "kitti", "nclt", "helipr"}));
  command->add_option("--profile", options->profile, "SCR error profile")
      ->required()
      ->check(CLI::IsMember(sim::scrProfileNames()));
  command->add_option("--seed", options->seed, "seed of the SCR errors and synthetic drift")
      ->check(CLI::Validator(
          [](const std::string& text) {
            std::uint64_t value = 0;
            const char* end = text.data() + text.size();
            const auto [stop, error] = std::from_chars(text.data(), end, value);
            return error == std::errc() && stop == end
                       ? std::string()
                       : "expected an integer in [0, 2^64 - 1], got '" + text + "'";
          },
          "UINT64"));
  command->add_option("--frames", options->frames, "frames a:b (half-open) of the ground truth");
  command->add_option("--out", options->out, "output directory")->required()->check(nonEmptyPath());
  command->add_flag("--compact", options->compact,
                    "round to 1 mm and 1e-7 (quaternions) for small bundled files");
  command->callback([options] { runSynth(*options); });
}

}  // namespace lcl::apps
