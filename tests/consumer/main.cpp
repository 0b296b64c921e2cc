// Builds against the installed lcl package as a user would: a round trip through the core API,
// and the fusion of docs/fusion.md ("From C++") on a case given as argv[1] (a directory with
// slam.tum, scr.tum and gt.tum).
#include <cstdio>
#include <string>

#include "lcl/core/se3.hpp"
#include "lcl/eval/metrics.hpp"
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
