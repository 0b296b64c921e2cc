#pragma once
// An SCR source that fails once, and a feed that counts what addFrame lets through: for the
// tests of a localizer that crashes mid-run.

#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "lcl/frontends/fusion_pipeline.hpp"

namespace lcl::frontends::testing {

/// Answers from `poses`; throws std::runtime_error the first time frame `failing_frame` is
/// asked for.
inline ScrSource failingOnceAt(const std::vector<ScrMeasurement>& poses,
                               std::size_t failing_frame) {
  auto failed = std::make_shared<bool>(false);
  return [&poses, failing_frame, failed](std::size_t i) {
    if (i == failing_frame && !*failed) {
      *failed = true;
      throw std::runtime_error("localizer crashed");
    }
    return std::optional<ScrMeasurement>(poses[i]);
  };
}

/// Gives every pose to the pipeline; returns how many addFrame calls threw runtime_error.
inline std::size_t addFramesCountingFailures(FusionPipeline& pipeline,
                                             const std::vector<SE3>& T_odom_body) {
  std::size_t failures = 0;
  for (const SE3& T : T_odom_body) {
    try {
      pipeline.addFrame(T);
    } catch (const std::runtime_error&) {
      ++failures;
    }
  }
  return failures;
}

}  // namespace lcl::frontends::testing
