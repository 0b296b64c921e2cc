// `lcl fuse` end to end, through the real binary: the outputs of a run on the bundled demo case,
// and bad inputs that must fail with one line naming file:line and leave nothing in --out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "lcl/io/extrinsics.hpp"
#include "lcl/io/trajectory.hpp"
#include "run_cli.hpp"

namespace lcl::apps {
namespace {

using io::testing::TempDir;
using testing::runLcl;

const std::string kDemo = std::string(LCL_BUNDLED_DATA_DIR) + "/cases/demo/";

std::size_t lineCount(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// `frames` frames at 0.1 s, 1 m per frame along x; the SCR poses equal the SLAM ones.
std::string straightTum(double time_offset = 0.0, int frames = 200) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < frames; ++i) {
    out << time_offset + 0.1 * i << ' ' << i << " 0 0 0 0 0 1\n";
  }
  return out.str();
}

/// The same poses as straightTum, as KITTI rows (no times).
std::string straightKitti(int frames) {
  std::ostringstream out;
  for (int i = 0; i < frames; ++i) out << "1 0 0 " << i << " 0 1 0 0 0 0 1 0\n";
  return out.str();
}

/// Names in `dir` that start with ".lcl-" (staged or moved-aside files left behind).
std::vector<std::string> leftovers(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".lcl-", 0) == 0) names.push_back(name);
  }
  return names;
}

/// Replaces line `line` (1-based) of `text`.
std::string withLine(const std::string& text, int line, const std::string& replacement) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string current;
  for (int k = 1; std::getline(in, current); ++k)
    out << (k == line ? replacement : current) << '\n';
  return out.str();
}

bool isEmptyOrAbsent(const std::string& dir) {
  return !std::filesystem::exists(dir) || std::filesystem::is_empty(dir);
}

struct FuseRun {
  testing::CliRun run;
  std::string out_dir;
};

/// `lcl fuse` on `slam` and `scr` (none if empty) with `extra` options, into dir/out.
FuseRun fuse(const TempDir& dir, const std::string& slam, const std::string& scr,
             std::vector<std::string> extra = {}) {
  FuseRun r;
  r.out_dir = dir.file("out");
  std::vector<std::string> args = {"fuse", "--slam", slam, "--out", r.out_dir};
  if (!scr.empty()) args.insert(args.end(), {"--scr", scr});
  args.insert(args.end(), extra.begin(), extra.end());
  r.run = runLcl(dir, args);
  return r;
}

void expectOneErrorLine(const FuseRun& r, const std::string& location, const std::string& what) {
  EXPECT_NE(r.run.exit_code, 0);
  EXPECT_EQ(lineCount(r.run.err), 1u) << r.run.err;
  EXPECT_EQ(r.run.err.rfind("lcl: error: ", 0), 0u) << r.run.err;
  EXPECT_NE(r.run.err.find(location), std::string::npos) << r.run.err;
  EXPECT_NE(r.run.err.find(what), std::string::npos) << r.run.err;
  EXPECT_TRUE(isEmptyOrAbsent(r.out_dir)) << "output left in " << r.out_dir;
}

TEST(FuseCommand, WritesEveryOutputOnTheDemoCase) {
  const TempDir dir;
  const FuseRun r = fuse(dir, kDemo + "slam.tum", kDemo + "scr.tum", {"--gt", kDemo + "gt.tum"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  for (const char* name : {"fused.tum", "fused.kitti", "metrics.json", "trajectory.png"}) {
    EXPECT_TRUE(std::filesystem::exists(r.out_dir + "/" + name)) << name;
  }
  EXPECT_TRUE(leftovers(r.out_dir).empty());
  EXPECT_EQ(lineCount(io::testing::readText(r.out_dir + "/fused.tum")), 2000u);
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  for (const char* key :
       {"\"frames\"", "\"scr_queries\"", "\"scr_priors_inserted\"", "\"slam\"", "\"scr\"",
        "\"fused\"", "\"ate_m\"", "\"are_deg\"", "\"rte_pct_100m\"", "\"rre_deg_100m\"",
        "\"end_point_m\"", "\"timing\"", "\"total_s\"", "\"frame_ms_p50\"", "\"frame_ms_p99\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key;
  }
  // No burst to recover from in the demo case: no world frame replaced.
  EXPECT_NE(metrics.find("\"recoveries\": []"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"challenges\": "), std::string::npos) << metrics;
  // The table laid out like the paper's Table 1.
  for (const char* row : {"SCR ", "SLAM ", "fused "}) {
    EXPECT_NE(r.run.out.find(row), std::string::npos) << r.run.out;
  }
}

TEST(FuseCommand, AcceptsQuaternionsRoundedToFourDecimals) {
  const TempDir dir;
  // PIN-SLAM writes 4 decimals: |q| = 1.000023 here.
  const std::string slam =
      dir.write("slam.tum", withLine(straightTum(), 3, "0.2 2 0 0 0.0012 -0.0043 0.0051 1.0000"));
  const FuseRun r = fuse(dir, slam, dir.write("scr.tum", straightTum()));
  EXPECT_EQ(r.run.exit_code, 0) << r.run.err;
}

TEST(FuseCommand, AFailedWriteKeepsThePreviousOutputs) {
  const TempDir dir;
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out + "/trajectory.png");  // cannot be replaced by a file
  const std::string old_fused = dir.write("out/fused.tum", "previous run\n");
  const FuseRun r =
      fuse(dir, dir.write("slam.tum", straightTum()), dir.write("scr.tum", straightTum()));
  EXPECT_NE(r.run.exit_code, 0);
  const std::size_t error_at = r.run.err.find("lcl: error: ");  // after the progress lines
  ASSERT_NE(error_at, std::string::npos) << r.run.err;
  EXPECT_EQ(lineCount(r.run.err.substr(error_at)), 1u) << r.run.err;
  EXPECT_NE(r.run.err.find("trajectory.png", error_at), std::string::npos) << r.run.err;
  EXPECT_EQ(io::testing::readText(old_fused), "previous run\n");
  EXPECT_FALSE(std::filesystem::exists(out + "/metrics.json"));
  EXPECT_FALSE(std::filesystem::exists(out + "/fused.kitti"));
  EXPECT_TRUE(leftovers(out).empty());
}

TEST(FuseCommand, ALoopClosurePastTheLastFrameIsAnError) {
  const TempDir dir;
  const std::string loops = dir.write(
      "loops.g2o",
      "# header\nEDGE_SE3:QUAT 10 200 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  const FuseRun r = fuse(dir, dir.write("slam.tum", straightTum()),
                         dir.write("scr.tum", straightTum()), {"--loops", loops});
  expectOneErrorLine(r, loops + ":2:", "past the last");
}

TEST(FuseCommand, AKittiGroundTruthIsPairedByIndex) {
  const TempDir dir;
  // SLAM times 1000 s on, so that the KITTI file's own times (index * 0.1 s) would pair none.
  const std::string slam = dir.write("slam.tum", straightTum(1000.0));
  const std::string scr = dir.write("scr.tum", straightTum(1000.0));
  const FuseRun r = fuse(
      dir, slam, scr, {"--gt", dir.write("gt.kitti", straightKitti(200)), "--anchor", "gt-first"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  EXPECT_NE(r.run.err.find("by index"), std::string::npos) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  EXPECT_NE(metrics.find("\"associated_poses\": 200"), std::string::npos) << metrics;

  // A longer ground truth (a SLAM run over the first frames of a sequence): its first poses.
  const TempDir longer;
  const FuseRun first_frames =
      fuse(longer, slam, scr, {"--gt", longer.write("gt.kitti", straightKitti(300))});
  ASSERT_EQ(first_frames.run.exit_code, 0) << first_frames.run.err;
  EXPECT_NE(io::testing::readText(first_frames.out_dir + "/metrics.json")
                .find("\"associated_poses\": 200"),
            std::string::npos);

  const TempDir other;
  const std::string short_gt = other.write("short.kitti", straightKitti(150));
  const FuseRun mismatch = fuse(other, slam, scr, {"--gt", short_gt});
  expectOneErrorLine(mismatch, short_gt, "--gt-times");

  // SLAM stamped on the sequence's own clock but starting 10 s in: by index it would be
  // compared with the first poses, so the ground truth's times are asked for.
  const TempDir later;
  const std::string late_slam = later.write("slam.tum", straightTum(10.4));
  const std::string gt = later.write("gt.kitti", straightKitti(300));
  expectOneErrorLine(fuse(later, late_slam, late_slam, {"--gt", gt}), gt,
                     "starts at t = 10.4 s, inside the sequence rather than at its first pose");
}

TEST(FuseCommand, RelativeErrorsOfATrajectoryShorterThan100mAreNull) {
  const TempDir dir;
  const std::string tum = straightTum(0.0, 50);
  const FuseRun r = fuse(dir, dir.write("slam.tum", tum), dir.write("scr.tum", tum),
                         {"--gt", dir.write("gt.tum", tum), "--anchor", "gt-first"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  EXPECT_NE(metrics.find("\"rte_pct_100m\": null"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"rpe_100m_segments\": 0"), std::string::npos) << metrics;
  EXPECT_NE(r.run.out.find("n/a"), std::string::npos) << r.run.out;
}

/// The number after the first `key` of a metrics.json text at or after `from` (NaN if absent).
double numberAfter(const std::string& metrics, const std::string& key, std::size_t from = 0) {
  const std::size_t at = from == std::string::npos ? from : metrics.find("\"" + key + "\": ", from);
  return at == std::string::npos ? std::nan("") : std::stod(metrics.substr(at + key.size() + 4));
}

/// The number after `key` in the object `object` of a metrics.json text (NaN if absent).
double metricOf(const std::string& metrics, const std::string& object, const std::string& key) {
  return numberAfter(metrics, key, metrics.find("\"" + object + "\""));
}

// SCR and ground truth of another body (rotated by pi about x, 0.957 m above the SLAM body, as
// PIN-SLAM's NCLT body is to NCLT's), on a drive along y: the extrinsic moves the SLAM poses
// into that body. Without it the SLAM motion along y is read as a motion along -y.
TEST(FuseCommand, ABodyExtrinsicMovesTheSlamPosesIntoTheScrBody) {
  const TempDir dir;
  std::ostringstream slam_body, other_body;
  slam_body.precision(17);
  other_body.precision(17);
  for (int i = 0; i < 200; ++i) {
    slam_body << 0.1 * i << " 0 " << i << " 0 0 0 0 1\n";
    other_body << 0.1 * i << " 0 " << i << " 0.957 1 0 0 0\n";
  }
  const std::string slam = dir.write("slam.tum", slam_body.str());
  const std::string scr = dir.write("scr.tum", other_body.str());
  const std::vector<std::string> with_gt = {"--gt", scr, "--anchor", "gt-first"};
  std::vector<std::string> with_extrinsic = with_gt;
  with_extrinsic.insert(with_extrinsic.end(), {"--body-extrinsic", "0 0 0.957 1 0 0 0"});
  const FuseRun moved = fuse(dir, slam, scr, with_extrinsic);
  ASSERT_EQ(moved.run.exit_code, 0) << moved.run.err;
  const std::string metrics = io::testing::readText(moved.out_dir + "/metrics.json");
  EXPECT_LT(metricOf(metrics, "fused", "ate_m"), 1e-3) << metrics;
  EXPECT_LT(metricOf(metrics, "slam", "ate_m"), 1e-6) << metrics;
  const FuseRun unmoved = fuse(dir, slam, scr, with_gt);
  ASSERT_EQ(unmoved.run.exit_code, 0) << unmoved.run.err;
  EXPECT_GT(metricOf(io::testing::readText(unmoved.out_dir + "/metrics.json"), "slam", "ate_m"),
            100.0);
  // An extrinsic that is not its own inverse: SCR poses T_world_bodySlam * T_bodySlam_bodyScr.
  const std::string text = "0.3 -0.2 0.5 0 0 0.38268343236508978 0.92387953251128674";
  io::Trajectory scr_body = io::readTrajectory(slam);
  for (io::StampedPose& pose : scr_body) {
    pose.T_world_body = pose.T_world_body * io::parseBodyExtrinsic(text);
  }
  const std::string scr45 = dir.file("scr45.tum");
  io::writeTrajectory(scr45, scr_body, io::TrajectoryFormat::kTum);
  const FuseRun yawed =
      fuse(dir, slam, scr45, {"--gt", scr45, "--anchor", "gt-first", "--body-extrinsic", text});
  ASSERT_EQ(yawed.run.exit_code, 0) << yawed.run.err;
  EXPECT_LT(metricOf(io::testing::readText(yawed.out_dir + "/metrics.json"), "fused", "ate_m"),
            1e-3);
  const TempDir bad;
  expectOneErrorLine(fuse(bad, slam, scr, {"--body-extrinsic", "0 0 1"}), "body extrinsic '0 0 1'",
                     "3 numbers");
}

// A known T_world_odom anchors the world frame without ground truth: the fused poses are the
// SLAM poses moved by it, and the run is the one gt-first makes from the same first pose.
TEST(FuseCommand, AKnownWorldFromOdomAnchorsTheWorldFrame) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum(0.0, 200));
  const std::string text = "50 -20 3 0 0 0.38268343236508978 0.92387953251128674";
  const SE3 T_world_odom = io::parsePoseText(text, "test");
  io::Trajectory world = io::readTrajectory(slam);
  for (io::StampedPose& pose : world) pose.T_world_body = T_world_odom * pose.T_world_body;
  const std::string scr = dir.file("scr.tum");
  io::writeTrajectory(scr, world, io::TrajectoryFormat::kTum);
  const FuseRun known = fuse(dir, slam, scr, {"--gt", scr, "--world-odom", text});
  ASSERT_EQ(known.run.exit_code, 0) << known.run.err;
  EXPECT_LT(metricOf(io::testing::readText(known.out_dir + "/metrics.json"), "fused", "ate_m"),
            1e-3);
  const TempDir other;
  const FuseRun gt_first = fuse(other, slam, scr, {"--gt", scr, "--anchor", "gt-first"});
  ASSERT_EQ(gt_first.run.exit_code, 0) << gt_first.run.err;
  EXPECT_EQ(io::testing::readText(known.out_dir + "/fused.tum"),
            io::testing::readText(gt_first.out_dir + "/fused.tum"));

  const TempDir bad;
  expectOneErrorLine(fuse(bad, slam, scr, {"--world-odom", "1 2 3"}), "--world-odom '1 2 3'",
                     "3 numbers (expected 'tx ty tz qx qy qz qw')");
  const FuseRun both = fuse(bad, slam, scr, {"--world-odom", text, "--anchor", "estimate"});
  EXPECT_EQ(both.run.exit_code, 2) << both.run.err;
  EXPECT_NE(both.run.err.find("--world-odom"), std::string::npos) << both.run.err;
}

// SCR stamped at KITTI's real frame period (0.1036 s) against frames taken at i * 0.1 s: the
// stamps drift apart and most SCR poses would pair with no frame, or with the wrong one.
TEST(FuseCommand, ScrOnAnotherTimeBaseIsAnErrorOrANote) {
  const TempDir dir;
  std::ostringstream kitti_times;
  kitti_times.precision(17);
  for (int i = 0; i < 200; ++i) kitti_times << 0.1036 * i << ' ' << i << " 0 0 0 0 0 1\n";
  const std::string scr = dir.write("scr.tum", kitti_times.str());
  const std::string kitti = dir.write("slam.kitti", straightKitti(200));
  expectOneErrorLine(fuse(dir, kitti, scr), scr,
                     "SCR poses within the time span of " + kitti +
                         " lie within 0.02 s of one of its frames, whose KITTI poses are taken at "
                         "i * 0.1 s: give their times with --slam-times");
  const TempDir other;
  const std::string slam = other.write("slam.tum", straightTum(0.0, 400));
  const FuseRun noted = fuse(other, slam, scr);
  ASSERT_EQ(noted.run.exit_code, 0) << noted.run.err;
  EXPECT_NE(noted.run.err.find("are they stamped on the same time base? (--scr-max-dt widens the "
                               "pairing)"),
            std::string::npos)
      << noted.run.err;
  // Another clock that shares two stamps with the SLAM frames and runs on beyond them.
  std::ostringstream shifted;
  shifted.precision(17);
  for (int i = 0; i < 200; ++i)
    shifted << 0.1 * i + (i < 2 ? 0.0 : 1000.5) << ' ' << i << " 0 0 0 0 0 1\n";
  const TempDir later;
  const std::string scr_later = later.write("scr.tum", shifted.str());
  const FuseRun outside = fuse(later, later.write("slam.tum", straightTum(0.0, 200)), scr_later,
                               {"--anchor", "gt-first", "--gt", later.file("slam.tum")});
  EXPECT_NE(outside.run.err.find(scr_later +
                                 ": only 2 of the 200 SCR poses lie within the time "
                                 "span of " +
                                 later.file("slam.tum") + ", where their rate puts about "),
            std::string::npos)
      << outside.run.err;
  // Same clock, other rates: SCR at 30 Hz over the first 10 s of 40, and at 2.5 Hz (every
  // fourth frame). Either every frame inside the SCR's span pairs, or every SCR pose does.
  const auto quiet = [&](const std::string& name, double period_s, int count) {
    std::ostringstream text;
    text.precision(17);
    for (int i = 0; i < count; ++i) {
      text << period_s * i << ' ' << 10 * period_s * i << " 0 0 0 0 0 1\n";
    }
    const TempDir run_dir;
    const std::string slam_400 = run_dir.write("slam.tum", straightTum(0.0, 400));
    const FuseRun run = fuse(run_dir, slam_400, run_dir.write(name, text.str()),
                             {"--gt", slam_400, "--anchor", "gt-first"});
    ASSERT_EQ(run.run.exit_code, 0) << run.run.err;
    EXPECT_EQ(run.run.err.find("time base"), std::string::npos) << name << ": " << run.run.err;
  };
  quiet("scr30hz.tum", 1.0 / 30.0, 300);
  quiet("scr2.5hz.tum", 0.4, 100);
  // At 1 Hz over 100 s, the SLAM frames over the first 40 s only: 40 of the 101 SCR poses lie
  // inside the SLAM's span, as their rate puts there.
  quiet("scr1hz_longer.tum", 1.0, 101);
}

TEST(FuseCommand, GroundTruthOnAnotherTimeBaseFailsBeforeTheRun) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum());
  const std::string gt = dir.write("gt.tum", straightTum(1000.0));
  const FuseRun r = fuse(dir, slam, slam, {"--gt", gt});
  expectOneErrorLine(r, gt, "no pose within 0.02 s of a pose of " + slam);
  EXPECT_NE(r.run.err.find("1000.000000..1019.900000 s"), std::string::npos) << r.run.err;
  EXPECT_FALSE(std::filesystem::exists(r.out_dir));
}

TEST(FuseCommand, AFailedRunRemovesTheOutputDirectoriesItMade) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum());
  const std::string one_scr_pose = dir.write("scr.tum", "0 0 0 0 0 0 0 1\n");
  const std::string out = dir.file("new/nested/out");
  const testing::CliRun run =
      runLcl(dir, {"fuse", "--slam", slam, "--scr", one_scr_pose, "--out", out});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("no anchor"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("new"))) << "left behind by the failed run";
}

// SCR stamped 0.03 s after the SLAM frames: paired only with a wider --scr-max-dt.
TEST(FuseCommand, ScrStampsOffsetBeyondTheToleranceNeedAWiderScrMaxDt) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum());
  const std::string scr = dir.write("scr.tum", straightTum(0.03));
  expectOneErrorLine(fuse(dir, slam, scr), scr, "no SCR timestamp within 0.02 s");
  const FuseRun wider = fuse(dir, slam, scr, {"--gt", slam, "--scr-max-dt", "0.04"});
  ASSERT_EQ(wider.run.exit_code, 0) << wider.run.err;
  EXPECT_LT(metricOf(io::testing::readText(wider.out_dir + "/metrics.json"), "fused", "ate_m"),
            1e-3);
  const FuseRun zero = fuse(dir, slam, scr, {"--scr-max-dt", "0"});
  EXPECT_EQ(zero.run.exit_code, 2);
  EXPECT_NE(zero.run.err.find("--scr-max-dt: must be a number > 0, got '0'"), std::string::npos)
      << zero.run.err;
}

// Ground truth stamped 0.03 s after the SLAM frames: paired (metrics, gt-first anchor) only
// with a wider --gt-max-dt, which the error names.
TEST(FuseCommand, GroundTruthStampsOffsetBeyondTheToleranceNeedAWiderGtMaxDt) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum());
  const std::string gt = dir.write("gt.tum", straightTum(0.03));
  const FuseRun narrow = fuse(dir, slam, slam, {"--gt", gt});
  expectOneErrorLine(narrow, gt, "no pose within 0.02 s of a pose of " + slam);
  EXPECT_NE(narrow.run.err.find("--gt-max-dt widens the tolerance"), std::string::npos)
      << narrow.run.err;
  for (const char* anchor : {"estimate", "gt-first"}) {
    const FuseRun wider =
        fuse(dir, slam, slam, {"--gt", gt, "--gt-max-dt", "0.04", "--anchor", anchor});
    ASSERT_EQ(wider.run.exit_code, 0) << anchor << ": " << wider.run.err;
    const std::string metrics = io::testing::readText(wider.out_dir + "/metrics.json");
    EXPECT_LT(metricOf(metrics, "fused", "ate_m"), 1e-3) << anchor;
    EXPECT_LT(metricOf(metrics, "scr", "ate_m"), 1e-3) << anchor;
  }
}

// Options that contradict each other are usage errors, not silently dropped.
TEST(FuseCommand, ContradictoryOptionsAreUsageErrors) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum());
  const FuseRun dense = fuse(dir, slam, slam, {"--strategy", "dense", "--interval", "50"});
  EXPECT_EQ(dense.run.exit_code, 2);
  EXPECT_NE(dense.run.err.find("--interval: applies to --strategy interval, not --strategy dense"),
            std::string::npos)
      << dense.run.err;
  const FuseRun by_default = fuse(dir, slam, slam, {"--interval", "50"});
  expectOneErrorLine(by_default, "--interval",
                     "the default strategy is dense: give --strategy interval");
  EXPECT_EQ(by_default.run.exit_code, 2);
  const std::string config = dir.write("turning.yaml", "strategy: turning\n");
  const FuseRun by_config = fuse(dir, slam, slam, {"--config", config, "--interval", "50"});
  expectOneErrorLine(by_config, config, "sets strategy turning: give --strategy interval");
  EXPECT_EQ(by_config.run.exit_code, 2);
  const FuseRun no_gt = fuse(dir, slam, slam, {"--anchor", "gt-first"});
  EXPECT_EQ(no_gt.run.exit_code, 2);
  EXPECT_NE(no_gt.run.err.find("--anchor: gt-first needs --gt"), std::string::npos)
      << no_gt.run.err;
  EXPECT_TRUE(isEmptyOrAbsent(no_gt.out_dir));
  const FuseRun interval = fuse(dir, slam, slam, {"--strategy", "interval", "--interval", "50"});
  EXPECT_EQ(interval.run.exit_code, 0) << interval.run.err;
}

// SGLoc's and LightLoc's test output, read as it is: no times (row k is frame k of
// --sgloc-frames, by default of --gt), the training-set mean translation subtracted, quaternions
// scalar first.
TEST(FuseCommand, ReadsSglocOutputsAsTheyAre) {
  const TempDir dir;
  std::ostringstream poses, pred_t, pred_q;
  for (int i = 0; i < 200; ++i) {
    poses << 0.1 * i << ' ' << i << " 5 1 0 0 0.6 0.8\n";
    pred_t << i - 100 << " 0 0\n";
    pred_q << "0.8 0 0 0.6\n";
  }
  const std::string slam = dir.write("slam.tum", poses.str());
  std::filesystem::create_directory(dir.file("pred"));
  dir.write("pred/pred_t.txt", pred_t.str());
  dir.write("pred/pred_q.txt", pred_q.str());
  const std::string stats = dir.write("stats.txt", "100 5 1\n10 10 10\n");
  for (const char* frames : {"--gt", "--sgloc-frames"}) {
    const FuseRun r =
        fuse(dir, slam, "", {"--sgloc", dir.file("pred"), "--sgloc-stats", stats, frames, slam});
    ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
    if (std::string(frames) == "--gt") {
      const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
      EXPECT_LT(metricOf(metrics, "scr", "ate_m"), 1e-9);
      EXPECT_LT(metricOf(metrics, "scr", "are_deg"), 1e-6);
      EXPECT_LT(metricOf(metrics, "fused", "ate_m"), 1e-3);
    }
  }
  // A KITTI ground truth gives the rows' times through --gt-times.
  std::ostringstream kitti, times;
  for (int i = 0; i < 200; ++i) {
    kitti << "0.28 -0.96 0 " << i << " 0.96 0.28 0 5 0 0 1 1\n";
    times << 0.1 * i << '\n';
  }
  const std::string gt_kitti = dir.write("gt.kitti", kitti.str());
  const FuseRun kitti_gt = fuse(dir, slam, "",
                                {"--sgloc", dir.file("pred"), "--sgloc-stats", stats, "--gt",
                                 gt_kitti, "--gt-times", dir.write("times.txt", times.str())});
  ASSERT_EQ(kitti_gt.run.exit_code, 0) << kitti_gt.run.err;
  EXPECT_LT(metricOf(io::testing::readText(kitti_gt.out_dir + "/metrics.json"), "scr", "ate_m"),
            1e-9);
  std::filesystem::remove_all(dir.file("out"));
  const std::string bad_q = dir.write("pred/pred_q.txt", withLine(pred_q.str(), 7, "0.8 0 0.6"));
  expectOneErrorLine(
      fuse(dir, slam, "", {"--sgloc", dir.file("pred"), "--sgloc-stats", stats, "--gt", slam}),
      bad_q + ":7", "");
  const FuseRun without_times =
      fuse(dir, slam, "", {"--sgloc", dir.file("pred"), "--sgloc-stats", stats});
  EXPECT_EQ(without_times.run.exit_code, 2);
  EXPECT_NE(without_times.run.err.find("--sgloc: needs the frames' times"), std::string::npos)
      << without_times.run.err;
  const FuseRun both = fuse(dir, slam, slam, {"--sgloc", dir.file("pred"), "--sgloc-stats", stats});
  EXPECT_EQ(both.run.exit_code, 2);
  EXPECT_NE(both.run.err.find("--scr excludes --sgloc"), std::string::npos) << both.run.err;
}

// SCR on part of the run, and SCR timestamps given twice: both said, the run goes on.
TEST(FuseCommand, PartialOrRepeatedScrIsNoted) {
  const TempDir dir;
  const std::string slam = dir.write("slam.tum", straightTum(0.0, 400));
  const std::string gt = dir.write("gt.tum", straightTum(0.0, 400));
  const FuseRun half = fuse(dir, slam, dir.write("half.tum", straightTum(20.0, 200)), {"--gt", gt});
  ASSERT_EQ(half.run.exit_code, 0) << half.run.err;
  EXPECT_NE(half.run.out.find("(the SCR row is over the 200 ground-truth poses paired with an SCR "
                              "pose; SLAM and fused are over 400)"),
            std::string::npos)
      << half.run.out;
  std::string twice;
  std::istringstream lines(straightTum());
  for (std::string line; std::getline(lines, line);) twice += line + "\n" + line + "\n";
  const std::string repeated = dir.write("twice.tum", twice);
  const FuseRun doubled = fuse(dir, dir.write("slam200.tum", straightTum()), repeated);
  ASSERT_EQ(doubled.run.exit_code, 0) << doubled.run.err;
  EXPECT_NE(doubled.run.err.find(repeated + ": 200 timestamps repeat the one before"),
            std::string::npos)
      << doubled.run.err;
}

// SCR on every other frame: the queries on frames without a pose are counted apart.
TEST(FuseCommand, CountsTheScrQueriesWithoutAPose) {
  const TempDir dir;
  std::string odd_frames;
  std::istringstream lines(straightTum(0.0, 400));
  int k = 0;
  for (std::string line; std::getline(lines, line); ++k) {
    if (k % 2 == 1) odd_frames += line + "\n";
  }
  const FuseRun r = fuse(dir, dir.write("slam.tum", straightTum(0.0, 400)),
                         dir.write("odd.tum", odd_frames), {"--strategy", "interval"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  const double without = numberAfter(metrics, "scr_queries_without_pose");
  EXPECT_GT(without, 0.0) << metrics;
  EXPECT_LT(without, numberAfter(metrics, "scr_queries")) << metrics;
  EXPECT_NE(r.run.out.find("; " + std::to_string(static_cast<int>(without)) +
                           " without a pose), priors "),
            std::string::npos)
      << r.run.out;
  // Every frame with a pose: none without, and the line does not mention it.
  const TempDir full;
  const FuseRun all =
      fuse(full, full.write("slam.tum", straightTum(0.0, 400)),
           full.write("scr.tum", straightTum(0.0, 400)), {"--strategy", "interval"});
  ASSERT_EQ(all.run.exit_code, 0) << all.run.err;
  EXPECT_EQ(
      numberAfter(io::testing::readText(all.out_dir + "/metrics.json"), "scr_queries_without_pose"),
      0.0);
  EXPECT_EQ(all.run.out.find("without a pose"), std::string::npos) << all.run.out;
}

// --max-query-fraction: dense over 400 frames with a 5 % budget asks the localizer at most 20
// times (the anchor's 8 samples first; a selection is made only with its 11-frame
// motion-consistency window); metrics.json and the summary line count the selections the
// budget refused.
TEST(FuseCommand, AQueryBudgetLimitsTheScrQueries) {
  const TempDir dir;
  const FuseRun r =
      fuse(dir, dir.write("slam.tum", straightTum(0.0, 400)),
           dir.write("scr.tum", straightTum(0.0, 400)), {"--max-query-fraction", "0.05"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  EXPECT_LE(numberAfter(metrics, "scr_queries"), 20.0) << metrics;
  EXPECT_GT(numberAfter(metrics, "scr_queries"), 20.0 - 11.0) << metrics;
  const double refused = numberAfter(metrics, "query_budget");
  EXPECT_GT(refused, 300.0) << metrics;
  EXPECT_NE(r.run.out.find("; " + std::to_string(static_cast<int>(refused)) +
                           " selections beyond the query budget), priors "),
            std::string::npos)
      << r.run.out;
  for (const char* bad : {"1.5", "-0.1", "nan", "1e-400", "abc"}) {
    const TempDir bad_dir;
    const FuseRun b = fuse(bad_dir, bad_dir.write("slam.tum", straightTum()),
                           bad_dir.write("scr.tum", straightTum()), {"--max-query-fraction", bad});
    EXPECT_NE(b.run.exit_code, 0) << bad;
    EXPECT_NE(b.run.err.find("--max-query-fraction"), std::string::npos) << b.run.err;
  }
}

// --strategy turning brings its own budget of 0.5 % of the frames: on the 2000-frame demo case
// 7 queries (4 for the anchor), key frames waiting for the budget, and a fused trajectory
// better than SLAM's; without the budget the same key frames cost 10 queries.
TEST(FuseCommand, TheTurningStrategyKeepsToHalfAPercentOfTheFrames) {
  const TempDir dir;
  const FuseRun r = fuse(dir, kDemo + "slam.tum", kDemo + "scr.tum",
                         {"--gt", kDemo + "gt.tum", "--strategy", "turning"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  const double queries = numberAfter(metrics, "scr_queries");
  EXPECT_LE(queries, 0.005 * numberAfter(metrics, "frames")) << metrics;
  EXPECT_GE(queries, 6.0) << metrics;
  EXPECT_LT(metricOf(metrics, "fused", "ate_m"), metricOf(metrics, "slam", "ate_m")) << metrics;
  const TempDir unlimited_dir;
  const FuseRun unlimited =
      fuse(unlimited_dir, kDemo + "slam.tum", kDemo + "scr.tum",
           {"--gt", kDemo + "gt.tum", "--strategy", "turning", "--max-query-fraction", "0"});
  ASSERT_EQ(unlimited.run.exit_code, 0) << unlimited.run.err;
  EXPECT_GT(numberAfter(io::testing::readText(unlimited.out_dir + "/metrics.json"), "scr_queries"),
            queries);
}

// --strategy with --config: the file is read over the defaults of the strategy the command line
// names, so a file written for dense still gives turning its budget; a budget the file sets
// (max_query_fraction: 0) wins over turning's.
TEST(FuseCommand, AConfigIsReadOverTheDefaultsOfTheStrategyGiven) {
  const TempDir dir;
  const std::string config = dir.write("dense.yaml", "strategy: dense\nscr_retry_frames: 3\n");
  const FuseRun r = fuse(dir, kDemo + "slam.tum", kDemo + "scr.tum",
                         {"--config", config, "--strategy", "turning"});
  ASSERT_EQ(r.run.exit_code, 0) << r.run.err;
  const std::string metrics = io::testing::readText(r.out_dir + "/metrics.json");
  const double queries = numberAfter(metrics, "scr_queries");
  EXPECT_LE(queries, 10.0) << metrics;
  EXPECT_GT(numberAfter(metrics, "query_budget"), 0.0) << metrics;
  const TempDir unlimited_dir;
  const std::string no_budget =
      unlimited_dir.write("turning.yaml", "strategy: turning\nmax_query_fraction: 0\n");
  const FuseRun unlimited =
      fuse(unlimited_dir, kDemo + "slam.tum", kDemo + "scr.tum", {"--config", no_budget});
  ASSERT_EQ(unlimited.run.exit_code, 0) << unlimited.run.err;
  EXPECT_GT(numberAfter(io::testing::readText(unlimited.out_dir + "/metrics.json"), "scr_queries"),
            queries);
}

TEST(FuseCommand, AConfigurationThatIsADirectoryIsAnError) {
  const TempDir dir;
  std::filesystem::create_directories(dir.file("config.yaml"));
  const FuseRun r =
      fuse(dir, dir.write("slam.tum", straightTum()), dir.write("scr.tum", straightTum()),
           {"--config", dir.file("config.yaml")});
  expectOneErrorLine(r, "config.yaml", "directory");
}

struct BadInput {
  const char* name;
  const char* slam_line_3;  // replaces line 3 of the SLAM file (nullptr: keep)
  double scr_time_offset;
  const char* config;  // YAML text (nullptr: none)
  const char* location;
  const char* what;
};

class FuseBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(FuseBadInput, FailsWithOneLineAndWritesNothing) {
  const BadInput& c = GetParam();
  const TempDir dir;
  std::string slam_text = straightTum();
  if (c.slam_line_3) slam_text = withLine(slam_text, 3, c.slam_line_3);
  const std::string slam = dir.write("slam.tum", slam_text);
  const std::string scr = dir.write("scr.tum", straightTum(c.scr_time_offset));
  std::vector<std::string> extra;
  if (c.config) extra = {"--config", dir.write("fusion.yaml", c.config)};
  const std::string location = std::string(c.config               ? dir.file("fusion.yaml")
                                           : c.location[0] == 'S' ? scr
                                                                  : slam) +
                               (c.config || c.location[0] != 'S' ? c.location : c.location + 1);
  expectOneErrorLine(fuse(dir, slam, scr, extra), location, c.what);
}

// `location` is appended to the file name: ":3:" means file:3; a leading 'S' names the SCR file.
INSTANTIATE_TEST_SUITE_P(
    Inputs, FuseBadInput,
    ::testing::Values(
        BadInput{"WrongColumnCount", "0.2 2 0 0 0 0 1", 0.0, nullptr, ":3:", "column"},
        BadInput{"NaN", "0.2 2 nan 0 0 0 0 1", 0.0, nullptr, ":3:", "finite"},
        BadInput{"NonUnitQuaternion", "0.2 2 0 0 0 0 0 0.9", 0.0, nullptr, ":3:", "quaternion"},
        BadInput{"TimeGoesBackwards", "0.05 2 0 0 0 0 0 1", 0.0, nullptr, ":3:", "time"},
        BadInput{"NoSharedTimestamps", nullptr, 1000.0, nullptr, "S",
                 "no SCR timestamp within 0.02 s of a SLAM timestamp"},
        BadInput{"InvalidYamlValue", nullptr, 0.0, "gate:\n  quantile: 2\n", ":2:", "quantile"},
        BadInput{"InvalidYamlValueBelowOthers", nullptr, 0.0,
                 "anchor:\n  mode: estimate\n  num_samples: 8\n  translation_tol_m: -3\n",
                 ":4:", "translation_tol_m"},
        BadInput{"PositionBeyondAnyMap", "0.2 2 1e20 0 0 0 0 1", 0.0, nullptr, ":3:", "1e+20"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace lcl::apps
