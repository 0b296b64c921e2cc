// `lcl fuse`: the paper's loosely coupled fusion of SLAM odometry and SCR poses from files.
//
//   1. read the SLAM trajectory (frames), the SCR poses (associated to frames by time), the
//      optional ground truth and loop closures, and the configuration;
//   2. run the FusionPipeline frame by frame (progress on stderr);
//   3. measure SLAM, SCR and fused against the ground truth (if given), print a table laid out
//      as the paper's Table 1;
//   4. write fused.tum, fused.kitti, metrics.json and trajectory.png beside their places in
//      --out and move them there only when all of them are written (io/output_files.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "commands.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/eval/error_stats.hpp"
#include "lcl/eval/json.hpp"
#include "lcl/eval/metrics.hpp"
#include "lcl/eval/plot.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/scr_frames.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "lcl/io/association.hpp"
#include "lcl/io/extrinsics.hpp"
#include "lcl/io/loops.hpp"
#include "lcl/io/output_files.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/sgloc.hpp"
#include "lcl/io/trajectory.hpp"
#include "trajectory_input.hpp"

namespace lcl::apps {
namespace {

namespace fs = std::filesystem;
using frontends::ScrMeasurement;

struct FuseOptions {
  std::string slam, slam_times, scr, gt, gt_times, loops, config, out;
  std::string sgloc_dir, sgloc_stats, sgloc_frames;  // --sgloc instead of --scr
  std::string strategy;                              // empty: the config's
  int interval = 0;                                  // 0: the config's
  std::string anchor;                                // empty: the config's
  std::string world_odom;                            // a known T_world_odom: anchors there
  bool no_gate = false;
  double max_query_fraction = -1.0;  // < 0: the config's
  std::string body_extrinsic;        // empty: the SLAM and SCR bodies are one
  double scr_max_dt_s = io::AssociationParams{}.max_time_difference_s;
  double gt_max_dt_s = eval::MetricsParams{}.time_association.max_time_difference_s;
};

/// How the ground truth is paired with the SLAM, fused and SCR poses' times.
io::AssociationParams groundTruthAssociation(const FuseOptions& o) {
  io::AssociationParams params = eval::MetricsParams{}.time_association;
  params.max_time_difference_s = o.gt_max_dt_s;
  return params;
}

struct FuseInputs {
  io::Trajectory slam;
  std::vector<std::optional<ScrMeasurement>> scr_by_frame;
  io::Trajectory scr_trajectory;
  std::optional<io::Trajectory> gt;
  std::vector<io::LoopClosure> loops;
};

/// The ground truth; a KITTI file without times is paired with the SLAM frames by index, which
/// needs one pose per frame.
io::Trajectory readGroundTruth(const FuseOptions& o, const io::Trajectory& slam) {
  LoadedTrajectory gt = loadTrajectory(o.gt, "auto", o.gt_times, "--gt-times");
  if (gt.has_real_times) return gt.poses;
  if (gt.poses.size() < slam.size()) {
    throw InvalidArgument(o.gt + ": KITTI poses carry no times, and there are fewer (" +
                          std::to_string(gt.poses.size()) + ") than SLAM frames (" +
                          std::to_string(slam.size()) +
                          ") to pair them by index; give their times with --gt-times");
  }
  // SLAM times inside the span KITTI's own clock (0.1036 s per frame from 0) would give the
  // ground truth, but not at its start: a run over a later part of the sequence, which index
  // pairing would compare with the sequence's first poses.
  constexpr double kKittiPeriodS = 0.1036;
  const double kitti_span_s = kKittiPeriodS * static_cast<double>(gt.poses.size() - 1);
  if (slam.front().t > 0.5 && slam.front().t <= kitti_span_s) {
    throw InvalidArgument(o.gt + ": KITTI poses carry no times, and " + o.slam +
                          " starts at t = " + numberForMessage(slam.front().t) +
                          " s, inside the sequence rather than at its first pose: pairing by "
                          "index would misplace every frame; give their times with --gt-times");
  }
  std::fprintf(stderr,
               "lcl fuse: %s: KITTI poses without times: the first %zu paired with the SLAM "
               "frames by index (the SLAM run starting at the ground truth's first pose; "
               "--gt-times otherwise)\n",
               o.gt.c_str(), slam.size());
  gt.poses.resize(slam.size());
  for (std::size_t i = 0; i < slam.size(); ++i) gt.poses[i].t = slam[i].t;
  return gt.poses;
}

std::string sglocFile(const FuseOptions& o, const char* name) {
  return (std::filesystem::path(o.sgloc_dir) / name).string();
}

/// The file the SCR poses come from, for messages.
std::string scrSourceName(const FuseOptions& o) {
  return o.sgloc_dir.empty() ? o.scr : sglocFile(o, "pred_t.txt");
}

/// The SCR poses: a pose file (--scr), or SGLoc's or LightLoc's test output as it is (--sgloc:
/// pred_t.txt and pred_q.txt, the mean translation of --sgloc-stats added back, row k at the
/// time of row k of --sgloc-frames, by default of --gt).
std::vector<io::ScrObservation> readScr(const FuseOptions& o) {
  if (o.sgloc_dir.empty()) return io::readScrPoses(o.scr);
  const bool from_gt = o.sgloc_frames.empty();
  const std::string frames_path = from_gt ? o.gt : o.sgloc_frames;
  const LoadedTrajectory frames =
      from_gt ? loadTrajectory(o.gt, "auto", o.gt_times, "--gt-times")
              : loadTrajectory(o.sgloc_frames, "auto", "", "--sgloc-frames");
  if (!frames.has_real_times) {
    throw InvalidArgument(frames_path + ": KITTI poses carry no times, and the rows of --sgloc " +
                          "need them" + (from_gt ? " (--gt-times gives them)" : ""));
  }
  io::SglocFiles files;
  files.pred_t_path = sglocFile(o, "pred_t.txt");
  files.pred_q_path = sglocFile(o, "pred_q.txt");
  files.pose_stats_path = o.sgloc_stats;
  files.frame_times = io::timesOf(frames.poses);
  return io::readSglocPredictions(files);
}

/// SCR stamped on another time base than the SLAM frames pairs only here and there, and then
/// with the wrong frames: fewer than half of the frames inside the SCR time span have an SCR
/// pose (not so when SCR runs at the LiDAR's rate or faster) and fewer than half of the SCR
/// poses inside the SLAM time span have a frame within the tolerance (not so when SCR runs
/// slower on the same clock), or the SCR poses inside the SLAM time span are fewer than half of
/// what their rate puts there (they share a few stamps and run on beyond: posesInSpan). An error
/// when the SLAM times are made up (KITTI without --slam-times), a note otherwise.
void checkTimeBases(const FuseOptions& o, const FuseInputs& in,
                    const std::vector<io::ScrObservation>& scr, bool slam_has_real_times) {
  const std::vector<double> frame_times = io::timesOf(in.slam);
  std::size_t frames_inside = 0, frames_paired = 0;
  for (std::size_t i = 0; i < frame_times.size(); ++i) {
    if (frame_times[i] < scr.front().t || frame_times[i] > scr.back().t) continue;
    ++frames_inside;
    frames_paired += in.scr_by_frame[i] ? 1 : 0;
  }
  std::size_t poses_inside = 0, poses_near_a_frame = 0;
  for (const io::ScrObservation& pose : scr) {
    if (pose.t < frame_times.front() || pose.t > frame_times.back()) continue;
    ++poses_inside;
    const double nearest = std::abs(frame_times[io::nearestIndex(frame_times, pose.t)] - pose.t);
    poses_near_a_frame += nearest <= o.scr_max_dt_s ? 1 : 0;
  }
  if (2 * frames_paired >= frames_inside) return;
  const PosesInSpan scr_in =
      posesInSpan(io::timesOf(in.scr_trajectory), frame_times.front(), frame_times.back());
  std::string what;
  if (scr_in.fewerThanHalfExpected()) {
    what = scrSourceName(o) + ": only " + std::to_string(poses_inside) + " of the " +
           std::to_string(scr.size()) + " SCR poses lie within the time span of " + o.slam +
           ", where their rate puts about " +
           std::to_string(static_cast<long long>(std::lround(scr_in.expected)));
  } else if (2 * poses_near_a_frame < poses_inside) {
    what = scrSourceName(o) + ": only " + std::to_string(poses_near_a_frame) + " of the " +
           std::to_string(poses_inside) + " SCR poses within the time span of " + o.slam +
           " lie within " + numberForMessage(o.scr_max_dt_s) + " s of one of its frames";
  } else {
    return;
  }
  if (!slam_has_real_times) {
    throw InvalidArgument(what + ", whose KITTI poses are taken at i * 0.1 s: give their times " +
                          "with --slam-times");
  }
  std::fprintf(stderr,
               "lcl fuse: %s: are they stamped on the same time base? (--scr-max-dt widens the "
               "pairing)\n",
               what.c_str());
}

FuseInputs readInputs(const FuseOptions& o) {
  FuseInputs in;
  const LoadedTrajectory slam = loadTrajectory(o.slam, "auto", o.slam_times, "--slam-times");
  in.slam = slam.poses;
  std::optional<SE3> T_bodySlam_bodyScr;
  if (!o.body_extrinsic.empty()) {
    // Fusion, outputs and metrics in the body of the SCR poses and the ground truth.
    T_bodySlam_bodyScr = io::parseBodyExtrinsic(o.body_extrinsic);
    in.slam = io::applyBodyExtrinsic(in.slam, *T_bodySlam_bodyScr);
  }
  const std::vector<io::ScrObservation> scr = readScr(o);
  in.scr_trajectory = io::toTrajectory(scr);
  io::AssociationParams association;
  association.max_time_difference_s = o.scr_max_dt_s;
  in.scr_by_frame = frontends::scrByFrame(in.slam, scr, association, scrSourceName(o));
  checkTimeBases(o, in, scr, slam.has_real_times);
  if (!slam.has_real_times) {
    std::fprintf(stderr,
                 "lcl fuse: %s: KITTI poses without times; frame i is taken at i * 0.1 s for "
                 "the SCR association (--slam-times gives the real ones)\n",
                 o.slam.c_str());
  }
  std::size_t repeated = 0;
  for (std::size_t k = 1; k < scr.size(); ++k) repeated += scr[k].t == scr[k - 1].t ? 1 : 0;
  if (repeated > 0) {
    std::fprintf(stderr,
                 "lcl fuse: %s: %zu timestamps repeat the one before; the first pose of each "
                 "time is the one paired\n",
                 scrSourceName(o).c_str(), repeated);
  }
  if (!o.gt.empty()) {
    in.gt = readGroundTruth(o, in.slam);
    requireTimeOverlap(in.slam, o.slam, *in.gt, o.gt, groundTruthAssociation(o), "--gt-max-dt",
                       "fuse");
  }
  if (!o.loops.empty()) {
    in.loops = io::readLoopClosures(o.loops);
    if (T_bodySlam_bodyScr) in.loops = io::applyBodyExtrinsic(in.loops, *T_bodySlam_bodyScr);
    for (const io::LoopClosure& loop : in.loops) {
      if (std::max(loop.i, loop.j) >= in.slam.size()) {
        throw ParseError(o.loops, loop.line,
                         "loop closure " + std::to_string(loop.i) + " -> " +
                             std::to_string(loop.j) + " refers to a frame past the last of " +
                             o.slam + " (" + std::to_string(in.slam.size()) + " frames)");
      }
    }
  }
  return in;
}

frontends::FusionConfig makeConfig(const FuseOptions& o) {
  std::optional<frontends::StrategyKind> strategy;
  if (!o.strategy.empty()) strategy = frontends::parseStrategyKind(o.strategy);
  frontends::FusionConfig c =
      o.config.empty()
          ? frontends::FusionConfig::defaultsFor(strategy.value_or(frontends::StrategyKind::kDense))
          : frontends::loadFusionConfig(o.config, strategy);
  if (o.interval > 0) {
    if (c.strategy != frontends::StrategyKind::kInterval) {
      const std::string source =
          o.config.empty() ? std::string("the default strategy is ") : o.config + " sets strategy ";
      // A usage error (exit 2) like the contradiction with --strategy the parser finds.
      throw CLI::ValidationError("--interval", "applies to the interval strategy, and " + source +
                                                   frontends::toString(c.strategy) +
                                                   ": give --strategy interval");
    }
    c.interval_frames = o.interval;
  }
  // A known T_world_odom anchors as the ground truth's first pose does: a tight prior on the
  // first frame, at T_world_odom * T_odom_body(0).
  if (o.anchor == "gt-first" || !o.world_odom.empty()) {
    c.fusion.anchor_mode = frontends::AnchorMode::kGroundTruthFirst;
  }
  if (o.anchor == "estimate") c.fusion.anchor_mode = frontends::AnchorMode::kEstimate;
  if (o.max_query_fraction >= 0.0) c.fusion.max_query_fraction = o.max_query_fraction;
  if (o.no_gate) {  // the paper's filters only
    c.gate_enabled = false;
    c.segment_enabled = false;
    c.motion_consistency.bypass_sigma_m = 0.0;
  }
  c.validate();
  return c;
}

/// The ground-truth pose at the first SLAM frame's time (for --anchor gt-first).
SE3 groundTruthAtFirstFrame(const FuseInputs& in, const FuseOptions& o) {
  if (!in.gt) throw InvalidArgument("--anchor gt-first needs --gt");
  const io::AssociationParams params = groundTruthAssociation(o);
  const auto pairs = io::associateByTime({in.slam.front().t}, io::timesOf(*in.gt), params);
  if (pairs.empty()) {
    throw InvalidArgument("--anchor gt-first: no ground-truth pose within " +
                          numberForMessage(params.max_time_difference_s) +
                          " s of the first SLAM frame (t = " + std::to_string(in.slam.front().t) +
                          " s; --gt-max-dt widens the tolerance)");
  }
  return (*in.gt)[pairs.front().second].T_world_body;
}

eval::JsonObject metricsJson(const eval::Metrics& m) {
  eval::JsonObject o;
  o.add("ate_m", m.ate_m.mean)
      .add("are_deg", m.are_deg.mean)
      .add("rte_pct_100m", m.rpe_100m.translation_percent)  // NaN (null) without segments
      .add("rre_deg_100m", m.rpe_100m.rotation_deg_per_100m)
      .add("rpe_100m_segments", m.rpe_100m.segments)
      .add("end_point_m", m.end_point_error_m)
      .add("associated_poses", m.associated_poses);
  return o;
}

void printTable(const eval::Metrics& scr, const eval::Metrics& slam, const eval::Metrics& fused) {
  std::printf("%-8s | %9s %9s | %11s %11s %14s\n", "Methods", "ATE", "ARE", "ATE/100m", "ARE/100m",
              "End Point Err");
  auto row = [](const char* name, const eval::Metrics& m) {
    if (m.rpe_100m.segments == 0) {  // shorter than 100 m
      std::printf("%-8s | %8.3fm %8.3f° | %11s %13s %12.3fm\n", name, m.ate_m.mean, m.are_deg.mean,
                  "n/a", "n/a", m.end_point_error_m);
      return;
    }
    std::printf("%-8s | %8.3fm %8.3f° | %10.3f%% %8.3f°/100m %12.3fm\n", name, m.ate_m.mean,
                m.are_deg.mean, m.rpe_100m.translation_percent, m.rpe_100m.rotation_deg_per_100m,
                m.end_point_error_m);
  };
  row("SCR", scr);
  row("SLAM", slam);
  row("fused", fused);
  if (scr.associated_poses != fused.associated_poses) {
    std::printf(
        "(the SCR row is over the %zu ground-truth poses paired with an SCR pose; SLAM and "
        "fused are over %zu)\n",
        scr.associated_poses, fused.associated_poses);
  }
}

void runFuse(const FuseOptions& o) {
  const frontends::FusionConfig config = makeConfig(o);  // a usage error before long reads
  std::optional<SE3> T_world_odom;
  if (!o.world_odom.empty()) T_world_odom = io::parsePoseText(o.world_odom, "--world-odom");
  const FuseInputs in = readInputs(o);
  io::OutputDirectory out_dir(o.out);  // before the run, not after it
  std::optional<SE3> first;
  if (T_world_odom) {
    first = *T_world_odom * in.slam.front().T_world_body;
  } else if (config.fusion.anchor_mode == frontends::AnchorMode::kGroundTruthFirst) {
    first = groundTruthAtFirstFrame(in, o);
  }
  frontends::FusionPipeline pipeline = frontends::makeFusionPipeline(
      config, [&](std::size_t frame) { return in.scr_by_frame[frame]; }, first);
  pipeline.setLogger(
      [](const std::string& line) { std::fprintf(stderr, "lcl fuse: %s\n", line.c_str()); });
  for (const io::LoopClosure& loop : in.loops) {
    pipeline.addLoopClosure(loop.i, loop.j, loop.T_i_j, loop.information);
  }
  for (const io::StampedPose& frame : in.slam) pipeline.addFrame(frame.T_world_body);
  const frontends::FusionResult result = pipeline.finish();
  const frontends::FusionSummary& s = result.summary;

  io::Trajectory fused(in.slam.size());
  for (std::size_t i = 0; i < fused.size(); ++i) fused[i] = {in.slam[i].t, result.T_world_body[i]};

  eval::JsonObject json;
  json.add("strategy", frontends::toString(config.strategy))
      .add("frames", s.frames)
      .add("scr_queries", s.scr_queries)
      .add("scr_queries_without_pose", s.scr_queries_without_pose)
      .add("scr_priors_inserted", s.scr_priors_inserted)
      .add("scr_priors_retracted", s.scr_priors_retracted)
      .add("scr_priors_final", s.prior_frames.size())
      .add("odometry_breaks", s.odometry_breaks.size())
      .add("loop_closures", s.loop_closures)
      .add("challenges", s.challenges)
      .add("recoveries", s.recoveries);
  if (config.fusion.odometry_bias.window_frames > 0) {
    const Vector3& b = s.odometry_bias;
    json.add("odometry_bias_m_per_frame", std::vector<double>{b.x(), b.y(), b.z()})
        .add("odometry_bias_windows", s.odometry_bias_windows);
  }
  eval::JsonObject rejections;
  for (const auto& [name, count] : s.rejections) rejections.add(name, count);
  json.add("rejections", rejections);
  eval::PlotLayers layers;
  layers.fused = eval::positionsOf(fused);
  for (std::size_t frame : s.prior_frames)
    layers.highlighted.push_back(fused[frame].T_world_body.translation());
  if (in.gt) {
    eval::MetricsParams world;  // globally referenced: no alignment
    world.time_association = groundTruthAssociation(o);
    eval::MetricsParams first_pose = world;
    first_pose.alignment = eval::Alignment::kFirstPose;
    const eval::Metrics slam_m = eval::computeMetrics(in.slam, *in.gt, first_pose);
    // The SCR poses are stamped on the SLAM clock or off it by up to --scr-max-dt.
    eval::MetricsParams scr_world = world;
    scr_world.time_association.max_time_difference_s = std::max(o.scr_max_dt_s, o.gt_max_dt_s);
    const eval::Metrics scr_m = eval::computeMetrics(in.scr_trajectory, *in.gt, scr_world);
    const eval::Metrics fused_m = eval::computeMetrics(fused, *in.gt, world);
    json.add("slam", metricsJson(slam_m))
        .add("scr", metricsJson(scr_m))
        .add("fused", metricsJson(fused_m));
    printTable(scr_m, slam_m, fused_m);
    layers.ground_truth = eval::positionsOf(*in.gt);
    io::Trajectory slam_world = in.slam;
    for (io::StampedPose& p : slam_world) p.T_world_body = slam_m.T_gt_est * p.T_world_body;
    layers.slam = eval::positionsOf(slam_world);
  } else {
    io::Trajectory slam_world = in.slam;
    for (io::StampedPose& p : slam_world) p.T_world_body = s.T_world_odom * p.T_world_body;
    layers.slam = eval::positionsOf(slam_world);
  }
  layers.scr_points = eval::positionsOf(in.scr_trajectory);
  eval::JsonObject timing;
  timing.add("total_s", s.total_s)
      .add("frame_ms_p50", eval::percentile(s.frame_ms, 0.5))
      .add("frame_ms_p99", eval::percentile(s.frame_ms, 0.99));
  json.add("timing", timing);
  std::string query_notes;
  if (s.scr_queries_without_pose > 0) {
    query_notes += "; " + std::to_string(s.scr_queries_without_pose) + " without a pose";
  }
  for (const auto& [filter, count] : s.rejections) {
    if (filter == "query_budget") {
      query_notes += "; " + std::to_string(count) + (count == 1 ? " selection" : " selections") +
                     " beyond the query budget";
    }
  }
  if (!s.recoveries.empty()) {
    std::printf("world frame replaced %zu time(s) after %zu challenge(s), last at frame %zu\n",
                s.recoveries.size(), s.challenges, s.recoveries.back());
  }
  std::printf(
      "frames %zu, SCR queries %zu (%.2f %%%s), priors %zu inserted, %zu retracted; "
      "%.3f s total, %.4f / %.4f ms per frame (p50 / p99)\n",
      s.frames, s.scr_queries,
      100.0 * static_cast<double>(s.scr_queries) / static_cast<double>(s.frames),
      query_notes.c_str(), s.scr_priors_inserted, s.scr_priors_retracted, s.total_s,
      eval::percentile(s.frame_ms, 0.5), eval::percentile(s.frame_ms, 0.99));

  io::OutputFiles outputs;
  const fs::path out(o.out);
  outputs.write((out / "fused.tum").string(), [&](const std::string& path) {
    io::writeTrajectory(path, fused, io::TrajectoryFormat::kTum);
  });
  outputs.write((out / "fused.kitti").string(), [&](const std::string& path) {
    io::writeTrajectory(path, fused, io::TrajectoryFormat::kKitti);
  });
  outputs.write((out / "metrics.json").string(),
                [&](const std::string& path) { eval::writeJsonFile(path, json); });
  eval::PlotOptions plot;
  plot.title = std::string("lcl fuse --strategy ") + frontends::toString(config.strategy);
  outputs.write((out / "trajectory.png").string(),
                [&](const std::string& path) { eval::writeTopViewPlot(path, layers, plot); });
  outputs.commit();
  out_dir.keep();
}

}  // namespace

void addFuseCommand(CLI::App& app) {
  auto options = std::make_shared<FuseOptions>();
  CLI::App* cmd = app.add_subcommand("fuse", "fuse SLAM odometry with SCR poses (paper's LCL)");
  cmd->add_option("--slam", options->slam, "SLAM trajectory (TUM/KITTI/NCLT), T_odom_body")
      ->required();
  cmd->add_option("--slam-times", options->slam_times, "times file of a KITTI --slam file");
  CLI::Option* scr =
      cmd->add_option("--scr", options->scr, "SCR poses (TUM + optional fit columns)");
  CLI::Option* sgloc = cmd->add_option(
      "--sgloc", options->sgloc_dir,
      "instead of --scr: an SGLoc/LightLoc test output folder (pred_t.txt, pred_q.txt)");
  scr->excludes(sgloc);
  cmd->add_option("--sgloc-stats", options->sgloc_stats,
                  "--sgloc: the pose stats file (NCLT_pose_stats.txt), whose first line, the "
                  "mean translation, is added back")
      ->needs(sgloc);
  sgloc->needs("--sgloc-stats");
  cmd->add_option("--sgloc-frames", options->sgloc_frames,
                  "--sgloc: a trajectory whose row k's time is that of the rows k of pred_t and "
                  "pred_q (default: --gt)")
      ->needs(sgloc);
  cmd->add_option("--gt", options->gt, "ground truth, for metrics and --anchor gt-first");
  cmd->add_option("--gt-times", options->gt_times,
                  "times file of a KITTI --gt file (without it: paired by index)");
  cmd->add_option("--loops", options->loops, "loop closures (g2o EDGE_SE3:QUAT, frame indices)");
  cmd->add_option("--config", options->config, "YAML configuration (config/fusion.yaml)");
  cmd->add_option("--strategy", options->strategy,
                  "dense|interval|turning|uncertainty|none (the config's keys are read over "
                  "this strategy's defaults)")
      ->check(CLI::IsMember({"dense", "interval", "turning", "uncertainty", "none"}));
  cmd->add_option("--interval", options->interval, "N of the interval strategy")
      ->check(positiveInteger());
  CLI::Option* anchor =
      cmd->add_option("--anchor", options->anchor, "world frame: estimate (default) | gt-first")
          ->check(CLI::IsMember({"estimate", "gt-first"}));
  cmd->add_option("--world-odom", options->world_odom,
                  "T_world_odom, known: the SLAM's odometry frame in the SCR map's world frame, "
                  "'tx ty tz qx qy qz qw'; the world frame is anchored there (a tight prior on "
                  "the first frame, as gt-first does from --gt) instead of estimated")
      ->excludes(anchor);
  cmd->add_flag(
      "--no-gate", options->no_gate,
      "the paper's filters only: no Mahalanobis gate, segment filter or motion-consistency "
      "bypass");
  cmd->add_option("--max-query-fraction", options->max_query_fraction,
                  "SCR query budget: the localizer is asked on at most this fraction of the "
                  "frames so far, the anchor's samples first (0: none; the config's "
                  "max_query_fraction, default 0; turning 0.005)")
      ->check(fractionNumber());
  cmd->add_option("--body-extrinsic", options->body_extrinsic,
                  "T_bodySlam_bodyScr: pose of the SCR and ground-truth body in the SLAM body, "
                  "'tx ty tz qx qy qz qw' or nclt-pin-slam; the SLAM poses (and loops) are "
                  "moved to that body, so fused.tum is of it");
  cmd->add_option("--scr-max-dt", options->scr_max_dt_s,
                  "largest |t_SCR - t_SLAM| (s) that pairs an SCR pose with a frame (0.02)")
      ->check(positiveFiniteNumber());
  cmd->add_option("--gt-max-dt", options->gt_max_dt_s,
                  "largest |t_GT - t| (s) that pairs a ground-truth pose with a SLAM, fused or "
                  "SCR pose (0.02)")
      ->check(positiveFiniteNumber());
  cmd->add_option("--out", options->out, "output folder")->required()->check(nonEmptyPath());
  cmd->callback([options] {
    if (options->scr.empty() && options->sgloc_dir.empty()) {
      throw CLI::ValidationError("--scr", "the SCR poses are needed (--scr, or --sgloc)");
    }
    if (!options->sgloc_dir.empty() && options->sgloc_frames.empty() && options->gt.empty()) {
      throw CLI::ValidationError("--sgloc", "needs the frames' times: --sgloc-frames or --gt");
    }
    if (options->interval > 0 && !options->strategy.empty() && options->strategy != "interval") {
      throw CLI::ValidationError(
          "--interval", "applies to --strategy interval, not --strategy " + options->strategy);
    }
    if (options->anchor == "gt-first" && options->gt.empty()) {
      throw CLI::ValidationError("--anchor", "gt-first needs --gt");
    }
    runFuse(*options);
  });
}

}  // namespace lcl::apps
