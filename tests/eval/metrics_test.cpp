// ATE/ARE, alignment, KITTI relative error and end point on trajectories with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "lcl/core/exceptions.hpp"
#include "lcl/eval/alignment.hpp"
#include "lcl/eval/error_stats.hpp"
#include "lcl/eval/metrics.hpp"

namespace lcl::eval {
namespace {

// A planar loop-free curve, 1 m between frames, n frames, at 10 Hz.
io::Trajectory curvedGroundTruth(int n) {
  io::Trajectory gt;
  double heading = 0.0;
  Vector3 p = Vector3::Zero();
  for (int k = 0; k < n; ++k) {
    gt.push_back({0.1 * k, SE3(SO3::Exp(Vector3(0, 0, heading)), p)});
    heading += 0.004 * std::sin(0.01 * k);
    p += SO3::Exp(Vector3(0, 0, heading)) * Vector3(1.0, 0, 0);
  }
  return gt;
}

TEST(Metrics, ConstantOffsetGivesThatAte) {
  const io::Trajectory gt = curvedGroundTruth(300);
  io::Trajectory est = gt;
  const Vector3 offset(0.3, -0.4, 0.0);  // 0.5 m
  for (io::StampedPose& pose : est) {
    pose.T_world_body = SE3(pose.T_world_body.rotation(), pose.T_world_body.translation() + offset);
  }
  const Metrics m = computeMetrics(est, gt);
  EXPECT_EQ(m.associated_poses, 300u);
  EXPECT_NEAR(m.ate_m.mean, 0.5, 1e-12);
  EXPECT_NEAR(m.ate_m.median, 0.5, 1e-12);
  EXPECT_NEAR(m.ate_m.rmse, 0.5, 1e-12);
  EXPECT_NEAR(m.ate_m.max, 0.5, 1e-12);
  EXPECT_NEAR(m.are_deg.max, 0.0, 1e-6);
  EXPECT_NEAR(m.end_point_error_m, 0.5, 1e-12);
  // A world offset does not change relative motion (over segments that exist).
  EXPECT_GT(m.rpe_100_800m.segments, 0u);
  EXPECT_NEAR(m.rpe_100_800m.translation_percent, 0.0, 1e-9);
  // First-pose alignment removes it.
  MetricsParams first;
  first.alignment = Alignment::kFirstPose;
  EXPECT_NEAR(computeMetrics(est, gt, first).ate_m.max, 0.0, 1e-9);
}

TEST(Metrics, RotatedCopyWithSe3AlignmentIsZero) {
  const io::Trajectory gt = curvedGroundTruth(200);
  const SE3 T_est_gt(SO3::Exp(Vector3(0.2, -0.1, 1.3)), Vector3(50, -20, 3));
  io::Trajectory est = gt;
  for (io::StampedPose& pose : est) pose.T_world_body = T_est_gt * pose.T_world_body;
  MetricsParams params;
  EXPECT_GT(computeMetrics(est, gt, params).ate_m.mean, 10.0);
  params.alignment = Alignment::kSe3;
  const Metrics m = computeMetrics(est, gt, params);
  EXPECT_EQ(m.alignment, Alignment::kSe3);
  EXPECT_LT(m.ate_m.max, 1e-9);
  EXPECT_LT(m.are_deg.max, 1e-6);
  EXPECT_TRUE(m.T_gt_est.isApprox(T_est_gt.inverse(), 1e-9));
}

// On a straight road (or standing still) the positions leave the rotation about the road free;
// the orientations decide it, so a rigid copy still has no rotation error.
TEST(Metrics, Se3AlignmentOfAStraightDriveTakesTheRollFromTheOrientations) {
  io::Trajectory gt;
  for (int k = 0; k < 60; ++k) {
    gt.push_back(
        {0.1 * k, SE3(SO3::Exp(Vector3(0.01 * std::sin(k), 0, 0.02 * k)), Vector3(1.0 * k, 0, 0))});
  }
  const SE3 T_est_gt(SO3::Exp(Vector3(0.698, 0.0, 0.0)), Vector3(3, 4, 5));  // 40 deg of roll
  for (const bool standing : {false, true}) {
    io::Trajectory est = gt;
    for (io::StampedPose& pose : est) {
      if (standing) pose.T_world_body = SE3(pose.T_world_body.rotation(), Vector3(7, 8, 9));
      pose.T_world_body = T_est_gt * pose.T_world_body;
    }
    io::Trajectory reference = gt;
    if (standing) {
      for (io::StampedPose& pose : reference) {
        pose.T_world_body = SE3(pose.T_world_body.rotation(), Vector3(7, 8, 9));
      }
    }
    MetricsParams params;
    params.alignment = Alignment::kSe3;
    const Metrics m = computeMetrics(est, reference, params);
    EXPECT_LT(m.ate_m.max, 1e-9) << standing;
    EXPECT_LT(m.are_deg.max, 1e-6) << standing;
  }
}

TEST(Metrics, AShortTrajectoryHasNoRelativeErrorRatherThanAPerfectOne) {
  const io::Trajectory gt = curvedGroundTruth(50);  // 49 m
  const Metrics m = computeMetrics(gt, gt);
  EXPECT_EQ(m.rpe_100m.segments, 0u);
  EXPECT_TRUE(std::isnan(m.rpe_100m.translation_percent));
  EXPECT_TRUE(std::isnan(m.rpe_100_800m.rotation_deg_per_100m));
  EXPECT_NE(formatMetrics(m).find("RPE 100 m:      n/a (0 segments"), std::string::npos)
      << formatMetrics(m);
  EXPECT_NE(toJson(m).str().find("\"translation_percent\": null"), std::string::npos);
}

TEST(Metrics, ANonFinitePoseIsRejected) {
  const io::Trajectory gt = curvedGroundTruth(300);
  io::Trajectory est = gt;
  est[120].T_world_body = SE3(est[120].T_world_body.rotation(), Vector3(std::nan(""), 0, 0));
  try {
    computeMetrics(est, gt);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("estimated pose 120 is not finite"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(computeMetrics(gt, est), InvalidArgument);
}

TEST(Metrics, RotationErrorIsTheAngleInDegrees) {
  const io::Trajectory gt = curvedGroundTruth(20);
  io::Trajectory est = gt;
  for (io::StampedPose& pose : est) {
    pose.T_world_body =
        pose.T_world_body * SE3(SO3::Exp(Vector3(0, 2.0 * kPi / 180.0, 0)), Vector3::Zero());
  }
  const Metrics m = computeMetrics(est, gt);
  EXPECT_NEAR(m.are_deg.mean, 2.0, 1e-9);
  EXPECT_NEAR(m.ate_m.max, 0.0, 1e-12);
}

TEST(Metrics, StatisticsOfKnownSet) {
  const ErrorStats s = computeStats({1.0, 2.0, 3.0, 10.0});
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt((1.0 + 4.0 + 9.0 + 100.0) / 4.0));
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(computeStats({3.0, 1.0, 2.0}).median, 2.0);
  EXPECT_EQ(computeStats({}).count, 0u);
}

TEST(Metrics, PercentileIsTheNearestRank) {
  // Unsorted on purpose; ranks round(q (n - 1)) of 1..11.
  const std::vector<double> values = {5, 1, 9, 3, 11, 7, 2, 8, 4, 10, 6};
  EXPECT_DOUBLE_EQ(percentile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(values, 0.5), 6.0);
  EXPECT_DOUBLE_EQ(percentile(values, 0.99), 11.0);  // round(9.9) = 10: the largest
  EXPECT_DOUBLE_EQ(percentile(values, 0.94), 10.0);  // round(9.4) = 9
  EXPECT_DOUBLE_EQ(percentile(values, 1.0), 11.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
  EXPECT_THROW(percentile(values, -0.01), InvalidArgument);
  EXPECT_THROW(percentile(values, 1.5), InvalidArgument);
  EXPECT_THROW(percentile(values, NAN), InvalidArgument);
}

TEST(Metrics, PairedInputsOfDifferentLengthsAreRejected) {
  const std::vector<SE3> two(2), three(3);
  EXPECT_THROW(translationErrors(two, three), InvalidArgument);
  EXPECT_THROW(rotationErrorsDeg(three, two), InvalidArgument);
  for (const Alignment alignment : {Alignment::kNone, Alignment::kFirstPose, Alignment::kSe3}) {
    EXPECT_THROW(alignmentTransform(two, three, alignment), InvalidArgument);
    EXPECT_THROW(alignmentTransform({}, {}, alignment), InvalidArgument);
  }
  EXPECT_THROW(alignmentTransform(two, two, Alignment::kSe3), InvalidArgument);  // < 3 pairs
}

// Straight line at 1 m per frame; the estimate travels (1 + s) m per frame (scale drift s).
TEST(RelativeError, StraightLineWithScaleDrift) {
  const double s = 0.02;
  std::vector<SE3> gt, est;
  for (int k = 0; k < 1000; ++k) {
    gt.emplace_back(SO3(), Vector3(k, 0, 0));
    est.emplace_back(SO3(), Vector3((1.0 + s) * k, 0, 0));
  }
  const std::vector<SegmentError> segments = kittiSegmentErrors(est, gt);
  ASSERT_FALSE(segments.empty());
  // The segment of L m ends at the first frame past L: L + 1 frames, error s (L + 1) / L.
  const RelativeErrorSummary r100 = summarizeSegments(segments, 100.0);
  EXPECT_NEAR(r100.translation_percent, 100.0 * s * 101.0 / 100.0, 1e-9);
  EXPECT_NEAR(r100.rotation_deg_per_100m, 0.0, 1e-9);
  // First frames 0, 10, ..., 890 fit a 100 m segment (the last needs frame 991 < 1000).
  EXPECT_EQ(r100.segments, 90u);
  const RelativeErrorSummary r800 = summarizeSegments(segments, 800.0);
  EXPECT_EQ(r800.segments, 20u);
  EXPECT_NEAR(r800.translation_percent, 100.0 * s * 801.0 / 800.0, 1e-9);
  const RelativeErrorSummary all = summarizeSegments(segments);
  EXPECT_GT(all.translation_percent, 100.0 * s);
  EXPECT_LT(all.translation_percent, r100.translation_percent);
}

TEST(RelativeError, ConstantYawRateDriftGivesRotationPerMetre) {
  // The estimate turns 0.001 rad per frame more than the straight ground truth.
  std::vector<SE3> gt, est;
  SE3 T;
  for (int k = 0; k < 400; ++k) {
    gt.emplace_back(SO3(), Vector3(k, 0, 0));
    est.push_back(T);
    T = T * SE3(SO3::Exp(Vector3(0, 0, 0.001)), Vector3(1, 0, 0));
  }
  RelativeErrorParams params;
  params.segment_lengths_m = {100};
  const RelativeErrorSummary r = summarizeSegments(kittiSegmentErrors(est, gt, params), 100.0);
  // 101 frames per segment: 0.101 rad over 100 m = 5.787 deg per 100 m.
  EXPECT_NEAR(r.rotation_deg_per_100m, 0.101 * 180.0 / kPi, 1e-9);
}

TEST(Metrics, AssociatesByTimeNotIndex) {
  const io::Trajectory gt = curvedGroundTruth(100);
  // The estimate starts 10 frames late.
  const io::Trajectory est(gt.begin() + 10, gt.end());
  const Metrics m = computeMetrics(est, gt);
  EXPECT_EQ(m.associated_poses, 90u);
  EXPECT_NEAR(m.ate_m.max, 0.0, 1e-12);
  MetricsParams by_index;
  by_index.association = Association::kByIndex;
  EXPECT_THROW(computeMetrics(est, gt, by_index), InvalidArgument);
  io::Trajectory far = est;
  for (io::StampedPose& pose : far) pose.t += 1000.0;
  EXPECT_THROW(computeMetrics(far, gt), InvalidArgument);
}

TEST(Metrics, JsonHasEveryMetricAndEscapes) {
  const io::Trajectory gt = curvedGroundTruth(50);
  const std::string json = toJson(computeMetrics(gt, gt)).str();
  for (const char* key :
       {"\"alignment\": \"none\"", "\"ate_m\"", "\"are_deg\"", "\"rmse\"", "\"median\"",
        "\"rpe_100m\"", "\"rpe_100_800m\"", "\"end_point_error_m\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
  }
  JsonObject o;
  o.add("text", "a \"quoted\"\nline")
      .add("nan", std::nan(""))
      .add("list", std::vector<double>{1, 2.5})
      .add("frames", std::vector<std::size_t>{3, 1835})
      .add("none", std::vector<std::size_t>{});
  EXPECT_EQ(o.str(),
            "{\n  \"text\": \"a \\\"quoted\\\"\\nline\",\n  \"nan\": null,\n  \"list\": [1, 2.5],\n"
            "  \"frames\": [3, 1835],\n  \"none\": []\n}");
  EXPECT_THROW(parseAlignment("sim3"), InvalidArgument);
  EXPECT_EQ(parseAlignment("first"), Alignment::kFirstPose);
}

}  // namespace
}  // namespace lcl::eval
