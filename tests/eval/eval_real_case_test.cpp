// The metrics on the real kitti00_sgloc case against the values in the data README; writes its
// plot to the test temp directory.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "lcl/eval/metrics.hpp"
#include "lcl/eval/plot.hpp"
#include "lcl/io/scr_poses.hpp"
#include "shared_data.hpp"

namespace lcl::eval {
namespace {

std::string caseFile(const std::string& name) {
  return std::string(LCL_SHARED_DATA_DIR) + "/cases/kitti00_sgloc/" + name;
}

class KittiSglocCase : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"gt.tum", "slam.tum", "scr.tum"}) {
      LCL_SKIP_UNLESS_SHARED_FILE(caseFile(name));
    }
    gt_ = io::readTrajectory(caseFile("gt.tum"));
    slam_ = io::readTrajectory(caseFile("slam.tum"));
    scr_ = io::readTrajectory(caseFile("scr.tum"));
  }
  io::Trajectory gt_, slam_, scr_;
};

TEST_F(KittiSglocCase, SlamOnlyFirstPoseAnchored) {
  MetricsParams params;
  params.alignment = Alignment::kFirstPose;
  const Metrics m = computeMetrics(slam_, gt_, params);
  EXPECT_EQ(m.associated_poses, 4541u);
  EXPECT_NEAR(m.ate_m.mean, 7.83, 0.01);
  EXPECT_NEAR(m.end_point_error_m, 9.28, 0.01);
  EXPECT_NEAR(m.are_deg.mean, 3.09, 0.01);
  EXPECT_GT(m.rpe_100m.segments, 400u);
}

TEST_F(KittiSglocCase, ScrOnly) {
  const Metrics m = computeMetrics(scr_, gt_);
  EXPECT_NEAR(m.ate_m.mean, 1.36, 0.01);
  EXPECT_NEAR(m.are_deg.mean, 4.00, 0.01);
}

TEST_F(KittiSglocCase, PlotOfTheCase) {
  MetricsParams params;
  params.alignment = Alignment::kFirstPose;
  const Metrics m = computeMetrics(slam_, gt_, params);
  PlotLayers layers;
  layers.ground_truth = positionsOf(gt_);
  for (const io::StampedPose& pose : slam_)
    layers.slam.push_back(m.T_gt_est * pose.T_world_body.translation());
  layers.scr_points = positionsOf(scr_);
  for (std::size_t k = 0; k < gt_.size(); k += 500)
    layers.highlighted.push_back(gt_[k].T_world_body.translation());
  PlotOptions options;
  options.title = "KITTI 00: ground truth, SLAM (first pose anchored), SCR";
  const std::string path = ::testing::TempDir() + "lcl_kitti00_sgloc.png";
  writeTopViewPlot(path, layers, options);
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 1000);
}

}  // namespace
}  // namespace lcl::eval
