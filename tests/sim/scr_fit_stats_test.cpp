#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "lcl/sim/scr_error_model.hpp"
#include "lcl/sim/trajectory_error.hpp"
#include "scr_test_helpers.hpp"
#include "test_trajectories.hpp"

namespace lcl::sim {
namespace {

TEST(ScrFitStats, StayInTheirRanges) {
  const Trajectory gt = testing::cityDrive(3000);
  for (const ScrErrorParams& profile : {sglocProfile(), lightlocCrossProfile()}) {
    const std::vector<ScrFrame> frames = simulateScr(gt, profile).frames;
    ASSERT_EQ(frames.size(), gt.size());
    for (const ScrFrame& f : frames) {
      EXPECT_GE(f.inlier_ratio, 0.0);
      EXPECT_LE(f.inlier_ratio, 1.0);
      EXPECT_GT(f.inlier_rmse_m, 0.0);
      EXPECT_GE(f.num_points, 50);
    }
  }
}

TEST(ScrFitStats, DegradeWithTheErrorOfNormalFramesButNotExactly) {
  const Trajectory gt = testing::cityDrive(8000);
  const ScrSimResult r = simulateScr(gt, sglocProfile());
  const FrameErrors e = frameErrors(toTrajectory(r), gt);
  std::vector<double> error, ratio, rmse;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    if (r.frames[k].in_burst) continue;
    error.push_back(e.translation_m[k] / 0.5 + e.rotation_rad[k] / 0.06);
    ratio.push_back(r.frames[k].inlier_ratio);
    rmse.push_back(r.frames[k].inlier_rmse_m);
  }
  const double corr_ratio = testing::pearson(error, ratio);
  const double corr_rmse = testing::pearson(error, rmse);
  EXPECT_LT(corr_ratio, -0.3);
  EXPECT_GT(corr_ratio, -0.95);  // noisy, not a function of the error
  EXPECT_GT(corr_rmse, 0.3);
  EXPECT_LT(corr_rmse, 0.95);
}

TEST(ScrFitStats, BurstsLookConfident) {
  const Trajectory gt = testing::cityDrive(8000);
  for (const ScrErrorParams& profile : {sglocProfile(), lightlocCrossProfile()}) {
    const ScrSimResult r = simulateScr(gt, profile);
    double ratio_burst = 0, ratio_normal = 0, rmse_burst = 0, rmse_normal = 0;
    for (const ScrFrame& f : r.frames) {
      (f.in_burst ? ratio_burst : ratio_normal) += f.inlier_ratio;
      (f.in_burst ? rmse_burst : rmse_normal) += f.inlier_rmse_m;
    }
    const double n_burst = static_cast<double>(r.burst_frames);
    const double n_normal = static_cast<double>(r.frames.size() - r.burst_frames);
    // A wrong place fits as well as the median normal frame, or better: the fit cannot tell.
    EXPECT_GT(ratio_burst / n_burst, ratio_normal / n_normal);
    EXPECT_LT(rmse_burst / n_burst, rmse_normal / n_normal);
  }
}

TEST(ScrErrorParams, ProfilesByName) {
  EXPECT_EQ(scrProfileNames(), (std::vector<std::string>{"sgloc", "lightloc-cross"}));
  EXPECT_EQ(scrProfile("sgloc").burst_fraction, sglocProfile().burst_fraction);
  EXPECT_EQ(scrProfile("lightloc-cross").burst_fraction, lightlocCrossProfile().burst_fraction);
  EXPECT_GT(lightlocCrossProfile().burst_fraction, 0.4);
  EXPECT_GE(lightlocCrossProfile().burst_min_frames, 100);
  try {
    scrProfile("lightloc");
    ADD_FAILURE() << "accepted an unknown profile";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'lightloc'"), std::string::npos) << e.what();
  }
  sglocProfile().validate();
  lightlocCrossProfile().validate();
}

TEST(ScrErrorParams, RejectInvalidValuesNamingTheField) {
  const Trajectory gt = testing::cityDrive(20);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectInvalid = [&](const ScrErrorParams& p, const char* field) {
    try {
      simulateScr(gt, p);
      ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ScrErrorParams p;
  p.horizontal_sigma_m = -1.0;
  expectInvalid(p, "horizontal_sigma_m");
  p = ScrErrorParams{};
  p.correlation_length_m = 0.0;
  expectInvalid(p, "correlation_length_m");
  p = ScrErrorParams{};
  p.white_rotation_sigma_rad = nan;
  expectInvalid(p, "white_rotation_sigma_rad");
  p = ScrErrorParams{};
  p.burst_fraction = 0.99;
  expectInvalid(p, "burst_fraction");
  p = ScrErrorParams{};
  p.burst_min_frames = 0;
  expectInvalid(p, "burst_min_frames");
  p = ScrErrorParams{};
  p.burst_min_frames = 30;
  p.burst_max_frames = 10;
  expectInvalid(p, "burst_min_frames");
  p = ScrErrorParams{};
  p.burst_offset_min_m = 60.0;
  expectInvalid(p, "burst_offset_min_m");
  p = ScrErrorParams{};
  p.burst_yaw_max_rad = 4.0;
  expectInvalid(p, "burst_yaw_max_rad");
  p = ScrErrorParams{};
  p.burst_flip_probability = 1.5;
  expectInvalid(p, "burst_flip_probability");
  p = ScrErrorParams{};
  p.fit.ratio_at_zero_error = 1.2;
  expectInvalid(p, "ratio_at_zero_error");
  p = ScrErrorParams{};
  p.fit.points_mean = 0.0;
  expectInvalid(p, "points_mean");
  p = ScrErrorParams{};
  p.yaw_axis_body = Vector3(1.0, 1.0, 0.0);
  expectInvalid(p, "yaw_axis_body");
  EXPECT_THROW(simulateScr(Trajectory{}, ScrErrorParams{}), InvalidArgument);
}

TEST(ScrErrorModel, ShortSequencesAndZeroBurstFraction) {
  ScrErrorParams p = sglocProfile();
  const ScrSimResult one = simulateScr(testing::straightLine(1), p);
  EXPECT_EQ(one.frames.size(), 1u);
  EXPECT_EQ(one.burst_frames, 0u);
  p.burst_fraction = 0.0;
  const ScrSimResult none = simulateScr(testing::cityDrive(2000), p);
  EXPECT_EQ(none.burst_count, 0u);
  for (const ScrFrame& f : none.frames) EXPECT_FALSE(f.in_burst);
}

}  // namespace
}  // namespace lcl::sim
