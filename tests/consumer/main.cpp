// Builds against the installed lcl package as a user would: a round trip through the core API,
// the README's pose graph solved by Levenberg-Marquardt, and the fusion of docs/fusion.md ("From
// C++") on a case given as argv[1] (a directory with slam.tum, scr.tum and gt.tum). `make
// consumer` builds it twice, the second time with -march=native: lcl's objects must keep one
// layout whatever the user's flags.
#include <algorithm>
#include <cstdio>
#include <string>

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/se3.hpp"
#include "lcl/eval/metrics.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/scr_frames.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"

int main(int argc, char** argv) {
  lcl::Vector6 xi;
  xi << 0.1, -0.2, 0.3, 1.0, 2.0, 3.0;
  const lcl::SE3 T_a_b = lcl::SE3::Exp(xi);
  const double error = (T_a_b.Log() - xi).norm();
  std::printf("lcl consumer: installed package found, Exp/Log round trip error %.3g\n", error);
  if (error > 1e-12) return 1;

  // A ring of 12 poses with exact odometry and one loop closure, from a perturbed start.
  using lcl::symbols::X;
  lcl::backend::FactorGraph graph;
  const auto noise = lcl::NoiseModel::Diagonal(
      (lcl::Vector6() << 0.002, 0.002, 0.002, 0.02, 0.02, 0.02).finished());  // [omega; v]
  const lcl::SE3 T_step =
      lcl::SE3::Exp((lcl::Vector6() << 0, 0, 0.5235987755982988, 2, 0, 0).finished());
  graph.emplace<lcl::PriorFactor>(X(0), lcl::SE3(), lcl::NoiseModel::Isotropic(6, 1e-3));
  lcl::Values initial;
  lcl::SE3 T_world_body;
  for (int i = 0; i < 12; ++i) {
    graph.emplace<lcl::BetweenFactor>(X(i), X((i + 1) % 12), T_step, noise);
    initial.insert(X(i), T_world_body * lcl::SE3::Exp(lcl::Vector6::Constant(0.01 * i)));
    T_world_body = T_world_body * T_step;
  }
  const lcl::Values optimized = lcl::backend::optimizeLevenbergMarquardt(graph, initial).values;
  double pose_error = 0.0;
  T_world_body = lcl::SE3();
  for (int i = 0; i < 12; ++i) {
    pose_error =
        std::max(pose_error, T_world_body.between(optimized.at<lcl::SE3>(X(i))).Log().norm());
    T_world_body = T_world_body * T_step;
  }
  std::printf("lcl consumer: pose graph of 12 poses solved, largest pose error %.3g\n", pose_error);
  if (!(pose_error < 1e-6)) return 1;
  if (argc < 2) return 0;

  const std::string dir = std::string(argv[1]) + "/";
  const lcl::io::Trajectory slam = lcl::io::readTrajectory(dir + "slam.tum");
  const auto scr =
      lcl::frontends::scrByFrame(slam, lcl::io::readScrPoses(dir + "scr.tum"), {}, dir + "scr.tum");
  const lcl::frontends::FusionConfig config;  // or loadFusionConfig("config/fusion.yaml")
  lcl::frontends::FusionPipeline pipeline =
      lcl::frontends::makeFusionPipeline(config, lcl::frontends::scrSourceOf(scr));
  for (const lcl::io::StampedPose& frame : slam) pipeline.addFrame(frame.T_world_body);
  const lcl::frontends::FusionResult result = pipeline.finish();

  lcl::io::Trajectory fused = slam;
  for (std::size_t i = 0; i < fused.size(); ++i) fused[i].T_world_body = result.T_world_body[i];
  const lcl::io::Trajectory gt = lcl::io::readTrajectory(dir + "gt.tum");
  const double fused_ate = lcl::eval::computeMetrics(fused, gt).ate_m.mean;
  lcl::eval::MetricsParams first_pose;
  first_pose.alignment = lcl::eval::Alignment::kFirstPose;
  const double slam_ate = lcl::eval::computeMetrics(slam, gt, first_pose).ate_m.mean;
  std::printf("lcl consumer: fused %zu frames, %zu SCR priors, ATE %.3f m (SLAM %.3f m)\n",
              result.T_world_body.size(), result.summary.scr_priors_inserted, fused_ate, slam_ate);
  return fused_ate < slam_ate ? 0 : 1;
}
