// `lcl eval`: ATE/ARE, KITTI relative error and end-point error of an estimated trajectory
// against ground truth (docs/metrics.md).
//
//   1. read both trajectories (format detected or named; KITTI files with an optional times file);
//   2. pair them by time (or by index when asked, or when a KITTI file has no times);
//   3. align (none | first | se3) and measure;
//   4. print the metrics and, if asked, write them as JSON.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "lcl/eval/metrics.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/extrinsics.hpp"
#include "lcl/io/trajectory.hpp"
#include "trajectory_input.hpp"

namespace lcl::apps {
namespace {

struct EvalOptions {
  std::string estimate;
  std::string estimate_format = "auto";
  std::string estimate_times;
  std::string ground_truth;
  std::string ground_truth_format = "auto";
  std::string ground_truth_times;
  std::string alignment = "none";
  std::string association;  // empty: by time unless a KITTI file has no times
  double max_time_difference_s = 0.02;
  std::string body_extrinsic;  // empty: the estimate and the ground truth are of one body
  std::string json;
};

void run(const EvalOptions& options) {
  if (!options.json.empty()) io::checkOutputPath(options.json);
  LoadedTrajectory estimate = loadTrajectory(options.estimate, options.estimate_format,
                                             options.estimate_times, "--est-times");
  if (!options.body_extrinsic.empty()) {
    estimate.poses =
        io::applyBodyExtrinsic(estimate.poses, io::parseBodyExtrinsic(options.body_extrinsic));
  }
  const LoadedTrajectory ground_truth = loadTrajectory(
      options.ground_truth, options.ground_truth_format, options.ground_truth_times, "--gt-times");

  eval::MetricsParams params;
  params.alignment = eval::parseAlignment(options.alignment);
  params.time_association.max_time_difference_s = options.max_time_difference_s;
  if (!options.association.empty()) {
    params.association = eval::parseAssociation(options.association);
  } else if (!estimate.has_real_times || !ground_truth.has_real_times) {
    params.association = eval::Association::kByIndex;
  }
  if (params.association == eval::Association::kByTime) {
    requireTimeOverlap(estimate.poses, options.estimate, ground_truth.poses, options.ground_truth,
                       params.time_association, "--max-dt", "eval");
  }
  const eval::Metrics metrics = eval::computeMetrics(estimate.poses, ground_truth.poses, params);
  std::cout << eval::formatMetrics(metrics);
  if (!options.json.empty()) {
    eval::JsonObject json;
    json.add("estimate", options.estimate).add("ground_truth", options.ground_truth);
    json.add("metrics", eval::toJson(metrics));
    eval::writeJsonFile(options.json, json);
  }
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "ATE/ARE, KITTI relative error (100 m, 100-800 m) and end-point error");
  cmd->add_option("--est", options->estimate, "estimated trajectory")->required();
  cmd->add_option("--gt", options->ground_truth, "ground-truth trajectory")->required();
  const auto formats = CLI::IsMember({"auto", "tum", "kitti", "nclt", "helipr"});
  cmd->add_option("--align", options->alignment, "none | first | se3 (default none)")
      ->check(CLI::IsMember({"none", "first", "se3"}));
  cmd->add_option("--est-format", options->estimate_format, "auto | tum | kitti | nclt | helipr")
      ->check(formats);
  cmd->add_option("--gt-format", options->ground_truth_format, "auto | tum | kitti | nclt | helipr")
      ->check(formats);
  cmd->add_option("--est-times", options->estimate_times, "times file of a KITTI estimate");
  cmd->add_option("--gt-times", options->ground_truth_times, "times file of a KITTI ground truth");
  cmd->add_option("--assoc", options->association,
                  "time | index (default: time, or index if a KITTI file has no times)")
      ->check(CLI::IsMember({"time", "index"}));
  cmd->add_option("--max-dt", options->max_time_difference_s,
                  "largest time difference of a pair (s, default 0.02)")
      ->check(positiveFiniteNumber());
  cmd->add_option("--body-extrinsic", options->body_extrinsic,
                  "pose of the ground truth's body in the estimate's body, 'tx ty tz qx qy qz "
                  "qw' or nclt-pin-slam: the estimate is moved into the ground truth's body");
  cmd->add_option("--json", options->json, "also write the metrics to this JSON file")
      ->check(nonEmptyPath());
  cmd->callback([options] { run(*options); });
}

}  // namespace lcl::apps
