// libFuzzer harness of the fusion (fuzz/README.md): the input is a SLAM trajectory and an SCR
// pose file, split at a line "---", and a first byte choosing the strategy and the anchor. Inputs
// the readers or the pipeline refuse must be refused with an lcl::Error; inputs they take must
// give a finite pose for every frame. Anything else (a crash, a sanitizer report, another
// exception, a non-finite fused pose) is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/scr_frames.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"

namespace {

constexpr std::size_t kMaxFrames = 400;  // keeps an input fast

std::string writeScratch(const std::string& suffix, const std::string& text) {
  const std::string path = "/dev/shm/lcl_fusion_fuzz_" + std::to_string(getpid()) + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(text.data(), 1, text.size(), file);
  std::fclose(file);
  return path;
}

void fuse(std::uint8_t choice, const std::string& slam_text, const std::string& scr_text) {
  using namespace lcl;
  const io::Trajectory slam = io::readTrajectory(writeScratch("_slam.tum", slam_text));
  if (slam.size() > kMaxFrames) return;
  const std::vector<io::ScrObservation> scr = io::readScrPoses(writeScratch("_scr.tum", scr_text));
  const frontends::StrategyKind kinds[] = {
      frontends::StrategyKind::kDense, frontends::StrategyKind::kInterval,
      frontends::StrategyKind::kTurning, frontends::StrategyKind::kUncertainty,
      frontends::StrategyKind::kNone};
  frontends::FusionConfig config = frontends::FusionConfig::defaultsFor(kinds[choice % 5]);
  config.interval_frames = 10;
  std::optional<SE3> first;
  if (choice & 0x80) {  // the gt-first anchor, at the SLAM's own first pose
    config.fusion.anchor_mode = frontends::AnchorMode::kGroundTruthFirst;
    first = slam.front().T_world_body;
  }
  frontends::FusionPipeline pipeline = frontends::makeFusionPipeline(
      config, frontends::scrSourceOf(frontends::scrByFrame(slam, scr)), first);
  for (const io::StampedPose& frame : slam) pipeline.addFrame(frame.T_world_body);
  const frontends::FusionResult result = pipeline.finish();
  if (result.T_world_body.size() != slam.size()) std::abort();
  for (const SE3& T : result.T_world_body) {
    if (!T.translation().allFinite() || !T.quaternion().coeffs().allFinite()) {
      std::fprintf(stderr, "a fused pose is not finite\n");
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::size_t split = text.find("\n---\n");
  if (split == std::string::npos) return 0;
  try {
    fuse(data[0], text.substr(0, split + 1), text.substr(split + 5));
  } catch (const lcl::Error&) {
  }
  return 0;
}
