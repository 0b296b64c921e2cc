// `lcl eval` end to end, through the real binary: the printed and JSON metrics are those of
// eval::computeMetrics on the same files, and bad input gives one error line.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "lcl/eval/metrics.hpp"
#include "lcl/io/trajectory.hpp"
#include "run_cli.hpp"

namespace lcl::apps {
namespace {

using io::testing::TempDir;
using testing::runLcl;

const std::string kDemo = std::string(LCL_BUNDLED_DATA_DIR) + "/cases/demo/";

std::string printed(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

TEST(EvalCommand, PrintsAndWritesTheMetricsOfTheLibrary) {
  const TempDir dir;
  const std::string json = dir.file("metrics.json");
  const testing::CliRun run = runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt",
                                           kDemo + "gt.tum", "--align", "se3", "--json", json});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2000 paired by time; alignment: se3"), std::string::npos) << run.out;

  const io::Trajectory estimate = io::readTrajectory(kDemo + "slam.tum");
  const io::Trajectory ground_truth = io::readTrajectory(kDemo + "gt.tum");
  eval::MetricsParams params;
  params.alignment = eval::Alignment::kSe3;
  const eval::Metrics expected = eval::computeMetrics(estimate, ground_truth, params);
  ASSERT_GT(expected.ate_m.mean, 0.1);  // SLAM drifts on the demo case
  EXPECT_NE(run.out.find(eval::formatMetrics(expected)), std::string::npos) << run.out;
  const std::string text = io::testing::readText(json);
  for (const double value : {expected.ate_m.mean, expected.ate_m.rmse, expected.are_deg.max,
                             expected.end_point_error_m}) {
    EXPECT_NE(text.find(printed(value)), std::string::npos) << printed(value) << " in\n" << text;
  }
  EXPECT_NE(text.find("\"alignment\": \"se3\""), std::string::npos) << text;
  const Vector3& t = expected.T_gt_est.translation();
  ASSERT_GT(t.norm(), 1e-3);  // the fit moves the drifting SLAM trajectory
  EXPECT_NE(text.find("\"translation_m\": [" + printed(t.x()) + ", " + printed(t.y()) + ", " +
                      printed(t.z()) + "]"),
            std::string::npos)
      << text;
}

TEST(EvalCommand, BadInputGivesOneLineAndNoJson) {
  const TempDir dir;
  const std::string bad = dir.write("bad.tum", "0 0 0 0 0 0 0 1\n0.1 nan 0 0 0 0 0 1\n");
  const std::string json = dir.file("metrics.json");
  const testing::CliRun run =
      runLcl(dir, {"eval", "--est", bad, "--gt", kDemo + "gt.tum", "--json", json});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(run.err.rfind("lcl: error: " + bad + ":2: ", 0), 0u) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(json));

  const testing::CliRun usage =
      runLcl(dir, {"eval", "--est", kDemo + "slam.tum", "--gt", kDemo + "gt.tum", "--align", "x"});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_EQ(usage.err.rfind("lcl: error: ", 0), 0u) << usage.err;
  EXPECT_EQ(usage.err.find('\n'), usage.err.size() - 1) << usage.err;
  EXPECT_NE(usage.err.find("--align"), std::string::npos) << usage.err;
}

}  // namespace
}  // namespace lcl::apps
