// SegmentFilter on synthetic streams: a burst of mutually consistent wrong SCR poses (one wrong
// place seen for many frames) after poses that became priors is rejected whole; the poses after
// it, and bursts the filter has no reason to suspect, are left to the gate.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/strategies/segment_filter.hpp"
#include "lcl/frontends/strategies/strategy.hpp"
#include "synthetic_stream.hpp"

namespace lcl::frontends {
namespace {

using testing::SyntheticStream;

Vector6 sideways(double metres) {
  Vector6 xi = Vector6::Zero();
  xi[4] = metres;
  return xi;
}

/// 100 frames at 1 m per frame; SCR frames [40, 60) are `offset_m` to the side, the rest exact.
SyntheticStream streamWithBurst(double offset_m) {
  SyntheticStream stream(SyntheticStream::drive(100, 1.0, {}));
  for (std::size_t i = 40; i < 60; ++i) stream.setScrError(i, sideways(offset_m));
  return stream;
}

/// Decides every frame with a dense selector and `filter` alone.
std::vector<bool> acceptedFrames(SyntheticStream& stream, const SegmentFilterParams& params) {
  std::vector<std::unique_ptr<Filter>> filters;
  filters.push_back(std::make_unique<SegmentFilter>(params));
  Strategy strategy(std::make_unique<DenseSelector>(), std::move(filters));
  std::vector<bool> accepted;
  for (const StrategyDecision& d : strategy.finish(stream)) accepted.push_back(d.accepted);
  return accepted;
}

TEST(SegmentFilter, RejectsABurstAfterTrustedPosesAndAcceptsTheReturn) {
  SyntheticStream stream = streamWithBurst(8.0);
  const std::vector<bool> accepted = acceptedFrames(stream, {});
  ASSERT_EQ(accepted.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(accepted[i], i < 40 || i >= 60) << "frame " << i;
  }
}

TEST(SegmentFilter, CountsSegmentsAtJumpsOnly) {
  SyntheticStream stream = streamWithBurst(8.0);
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 100; ++i) {
    const FilterVerdict verdict = filter.check(stream, i, *stream.scr(i));
    filter.observe(i, verdict.accepted);
    if (i == 40 || i == 60) {
      EXPECT_NEAR(verdict.translation_stat, 8.0, 1e-9) << "frame " << i;
    }
  }
  EXPECT_EQ(filter.segments(), 3u);
  // A jump below the thresholds is no jump.
  SyntheticStream small = streamWithBurst(2.0);
  SegmentFilter lenient(SegmentFilterParams{});
  for (std::size_t i = 0; i < 100; ++i) lenient.check(small, i, *small.scr(i));
  EXPECT_EQ(lenient.segments(), 1u);
}

TEST(SegmentFilter, LeavesABurstToTheGateWhenNothingWasTrusted) {
  SyntheticStream stream = streamWithBurst(8.0);
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_TRUE(filter.check(stream, i, *stream.scr(i)).accepted) << "frame " << i;
    filter.observe(i, false);  // a later filter rejected every pose
  }
}

TEST(SegmentFilter, ReleasesASuspectSegmentOnceTheEstimateIsUncertainEnough) {
  SyntheticStream stream = streamWithBurst(8.0);
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 50; ++i) {
    const bool accepted = filter.check(stream, i, *stream.scr(i)).accepted;
    EXPECT_EQ(accepted, i < 40) << "frame " << i;
    filter.observe(i, accepted);
  }
  // RMS position error sqrt(3 * 25) = 8.7 m now covers the 8 m jump.
  stream.setMarginal(Matrix6::Identity() * 25.0);
  EXPECT_TRUE(filter.check(stream, 50, *stream.scr(50)).accepted);
}

TEST(SegmentFilter, KeepsTheSuspicionAcrossAGapInTheScrStream) {
  SyntheticStream stream = streamWithBurst(8.0);
  for (std::size_t i = 45; i < 51; ++i) stream.dropScr(i);  // 6 frames without a pose
  const std::vector<bool> accepted = acceptedFrames(stream, {});
  ASSERT_EQ(accepted.size(), 100u);  // frames without a pose are decided as "no_scr_pose"
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(accepted[i], i < 40 || i >= 60) << "frame " << i;
  }
}

TEST(SegmentFilter, ARotationJumpIsReleasedOnlyByRotationUncertainty) {
  // A burst that is the right place but turned by 0.6 rad: no translation jump at all.
  SyntheticStream stream(SyntheticStream::drive(60, 1.0, {}));
  Vector6 turned = Vector6::Zero();
  turned[2] = 0.6;
  for (std::size_t i = 40; i < 60; ++i) stream.setScrError(i, turned);
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 50; ++i) {
    const bool accepted = filter.check(stream, i, *stream.scr(i)).accepted;
    EXPECT_EQ(accepted, i < 40) << "frame " << i;
    filter.observe(i, accepted);
  }
  Matrix6 marginal = Matrix6::Identity() * 0.01;
  marginal.block<3, 3>(3, 3) = Matrix3::Identity() * 100.0;  // large position uncertainty only
  stream.setMarginal(marginal);
  EXPECT_FALSE(filter.check(stream, 50, *stream.scr(50)).accepted);
  marginal.block<3, 3>(0, 0) = Matrix3::Identity() * 0.25;  // RMS rotation error 0.87 rad
  stream.setMarginal(marginal);
  EXPECT_TRUE(filter.check(stream, 51, *stream.scr(51)).accepted);
}

TEST(SegmentFilter, AcceptsAJumpTowardsTheEstimate) {
  // The trusted segment was itself wrong (frames 0-39 all 8 m off); the jump at 40 lands on the
  // estimate, so it is the return to the truth, not a burst.
  SyntheticStream stream(SyntheticStream::drive(60, 1.0, {}));
  for (std::size_t i = 0; i < 40; ++i) stream.setScrError(i, sideways(8.0));
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 60; ++i) {
    const FilterVerdict verdict = filter.check(stream, i, *stream.scr(i));
    EXPECT_TRUE(verdict.accepted) << "frame " << i;
    filter.observe(i, true);
  }
  EXPECT_EQ(filter.segments(), 2u);
}

TEST(SegmentFilter, DoesNotCompareCandidatesFarApart) {
  SyntheticStream stream = streamWithBurst(8.0);
  SegmentFilter filter(SegmentFilterParams{});
  for (std::size_t i = 0; i < 100; i += 10) {
    const FilterVerdict verdict = filter.check(stream, i, *stream.scr(i));
    EXPECT_TRUE(verdict.accepted) << "frame " << i;
    filter.observe(i, true);
  }
  EXPECT_EQ(filter.segments(), 10u);  // every candidate starts an unlinked segment
}

TEST(SegmentFilter, RejectsInvalidParameters) {
  SegmentFilterParams p;
  p.jump_translation_m = 0.0;
  EXPECT_THROW(SegmentFilter{p}, InvalidArgument);
  p = {};
  p.jump_rotation_rad = -1.0;
  EXPECT_THROW(SegmentFilter{p}, InvalidArgument);
  p = {};
  p.max_link_gap_frames = 0;
  EXPECT_THROW(SegmentFilter{p}, InvalidArgument);
  p = {};
  p.release_sigmas = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SegmentFilter{p}, InvalidArgument);
}

}  // namespace
}  // namespace lcl::frontends
