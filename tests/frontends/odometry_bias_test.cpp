// OdometryBiasEstimator: recovers a constant translation bias of the odometry where priors hold
// the estimate, and the pipeline uses it to bridge a stretch without SCR poses.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/odometry_bias.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "synthetic_stream.hpp"

namespace lcl::frontends {
namespace {

using testing::SyntheticStream;

std::vector<SE3> curvyDrive(std::size_t n) {
  std::vector<double> yaw_rate(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) yaw_rate[j] = 0.02 * std::sin(0.01 * static_cast<double>(j));
  return SyntheticStream::drive(n, 0.9, yaw_rate);
}

/// SLAM poses whose every motion is the true one plus `bias` in the translation (body frame).
std::vector<SE3> biasedOdometry(const std::vector<SE3>& gt, const Vector3& bias) {
  std::vector<SE3> slam{SE3()};
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const SE3 T_true = gt[i - 1].between(gt[i]);
    slam.push_back(slam.back() * SE3(T_true.rotation(), T_true.translation() + bias));
  }
  return slam;
}

/// The estimate and the SCR poses are the ground truth; the SLAM poses carry a bias.
class BiasedStream final : public FrameAccess {
 public:
  BiasedStream(std::vector<SE3> gt, std::vector<SE3> slam)
      : gt_(std::move(gt)), slam_(std::move(slam)) {}
  void setNewest(std::size_t i) { newest_ = i; }
  std::size_t newest() const override { return newest_; }
  const SE3& slamPose(std::size_t i) const override { return slam_.at(i); }
  const std::optional<ScrMeasurement>& scr(std::size_t i) override {
    scr_ = ScrMeasurement{gt_.at(i), std::nullopt};
    return scr_;
  }
  SE3 estimate(std::size_t i) const override { return gt_.at(i); }
  Matrix6 marginalCovariance(std::size_t /*i*/) const override { return Matrix6::Identity(); }
  Matrix6 scrCovariance(const ScrMeasurement& /*scr*/) const override {
    return Matrix6::Identity();
  }

 private:
  std::vector<SE3> gt_, slam_;
  std::size_t newest_ = 0;
  std::optional<ScrMeasurement> scr_;
};

TEST(OdometryBias, RecoversAConstantTranslationBias) {
  const Vector3 bias(-0.019, 0.004, 0.024);  // SiMpLE on MulRan DCC_01, m per frame
  const std::vector<SE3> gt = curvyDrive(1000);
  BiasedStream stream(gt, biasedOdometry(gt, bias));
  OdometryBiasParams params;
  params.window_frames = 100;
  OdometryBiasEstimator estimator(params);
  const std::vector<bool> has_prior(gt.size(), true);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    stream.setNewest(i);
    estimator.observe(stream, has_prior);
    if (i == 198) {
      EXPECT_EQ(estimator.windowsUsed(), 0u) << "the window [0, 100) is measured at frame 199";
    }
  }
  EXPECT_EQ(estimator.windowsUsed(), 9u);  // windows ending at 100, 200, ..., 900
  EXPECT_LT((estimator.bias() - bias).norm(), 1e-9);
  const SE3 corrected = estimator.corrected(stream.slamPose(500).between(stream.slamPose(501)));
  EXPECT_LT((corrected.translation() - gt[500].between(gt[501]).translation()).norm(), 1e-9);
  EXPECT_LT(corrected.rotation().between(gt[500].between(gt[501]).rotation()).angle(), 1e-9);
}

TEST(OdometryBias, UsesOnlyWindowsHeldByPriors) {
  const std::vector<SE3> gt = curvyDrive(600);
  BiasedStream stream(gt, biasedOdometry(gt, Vector3(0.05, 0, 0)));
  OdometryBiasParams params;
  params.window_frames = 100;
  params.min_prior_fraction = 0.5;
  OdometryBiasEstimator estimator(params);
  std::vector<bool> has_prior(gt.size(), false);
  for (std::size_t k = 0; k < gt.size(); k += 3) has_prior[k] = true;  // a third of the frames
  for (std::size_t i = 0; i < gt.size(); ++i) {
    stream.setNewest(i);
    estimator.observe(stream, has_prior);
  }
  EXPECT_EQ(estimator.windowsUsed(), 0u);
  EXPECT_EQ(estimator.bias(), Vector3::Zero());
  const SE3 T(SO3(), Vector3(1, 2, 3));
  EXPECT_EQ(estimator.corrected(T).translation(), T.translation());
}

TEST(OdometryBias, ValidatesItsParameters) {
  auto message = [](OdometryBiasParams p) {
    try {
      p.validate();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  OdometryBiasParams p;
  EXPECT_EQ(message(p), "");
  p.window_frames = -1;
  EXPECT_NE(message(p).find("bias_window_frames"), std::string::npos);
  p = {};
  p.min_prior_fraction = 0;
  EXPECT_NE(message(p).find("bias_min_prior_fraction"), std::string::npos);
  p = {};
  p.smoothing = 1.5;
  EXPECT_NE(message(p).find("bias_smoothing"), std::string::npos);
  try {
    parseFusionConfig("odometry:\n  bias_window_frames: -5\n", "test.yaml");
    ADD_FAILURE() << "a negative bias window was accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bias_window_frames"), std::string::npos) << e.what();
  }
}

/// 900 frames of SCR poses (0.3 m noise) with no SCR pose on frames 500-799, and an odometry with
/// a 3 % forward and 2 % vertical bias: the estimated bias bridges the gap.
TEST(OdometryBias, BridgesAStretchWithoutScrPoses) {
  const std::vector<SE3> gt = curvyDrive(900);
  const std::vector<SE3> slam = biasedOdometry(gt, Vector3(0.027, 0, 0.018));
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<std::optional<ScrMeasurement>> scr(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (i >= 500 && i < 800) continue;
    Vector6 noise;
    noise << 0.01 * unit(rng), 0.01 * unit(rng), 0.01 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng),
        0.3 * unit(rng);
    scr[i] = ScrMeasurement{gt[i] * SE3::Exp(noise), std::nullopt};
  }
  auto gapError = [&](int window_frames) {
    FusionConfig config;
    config.fusion.odometry_bias.window_frames = window_frames;
    FusionPipeline pipeline(config.fusion, makeStrategy(config),
                            [&](std::size_t i) { return scr[i]; });
    for (const SE3& T : slam) pipeline.addFrame(T);
    const FusionResult result = pipeline.finish();
    double sum = 0;
    for (std::size_t i = 500; i < 800; ++i) {
      sum += (result.T_world_body[i].translation() - gt[i].translation()).norm();
    }
    return std::make_pair(sum / 300.0, result.summary.odometry_bias);
  };
  const auto [without, zero] = gapError(0);
  const auto [with, bias] = gapError(100);
  EXPECT_EQ(zero, Vector3::Zero());
  EXPECT_NEAR(bias.x(), 0.027, 0.005);
  // A vertical creep and a tilt of the estimate look alike on gentle curves: the fused
  // trajectory takes part of it as pitch, which bridges the gap just as well.
  EXPECT_GT(bias.z(), 0.005);
  EXPECT_LT(bias.z(), 0.023);
  EXPECT_LT(with, 0.5 * without) << "without " << without << " m, with " << with << " m";
}

}  // namespace
}  // namespace lcl::frontends
