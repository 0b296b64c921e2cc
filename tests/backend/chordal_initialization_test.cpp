#include "lcl/backend/chordal_initialization.hpp"

#include <gtest/gtest.h>

#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/exceptions.hpp"
#include "test_graphs.hpp"

namespace lcl::backend::test {
namespace {

using symbols::X;

/// Noiseless loop with the initial values scrambled (except the anchor).
TestProblem noiselessScrambled() {
  TestProblem p = noisyLoop(12, 0.0);
  std::mt19937 rng(7);
  Values scrambled;
  for (Key key : p.initial.keys()) {
    const SE3& T = p.initial.at<SE3>(key);
    scrambled.insert(key, key == X(0) ? T : T.retract(randomTangent(rng, 0.8, 2.0)));
  }
  p.initial = scrambled;
  return p;
}

TEST(ChordalInitialization, RecoversExactPosesOnANoiselessGraph) {
  const TestProblem truth = noisyLoop(12, 0.0);  // its chained odometry is the truth
  const TestProblem p = noiselessScrambled();
  const Values init = initializeChordal(p.graph, p.initial, X(0));
  ASSERT_EQ(init.size(), p.initial.size());
  for (Key key : truth.initial.keys()) {
    const SE3& T = init.at<SE3>(key);
    const SE3& T_true = truth.initial.at<SE3>(key);
    EXPECT_LT((T.rotation().matrix() - T_true.rotation().matrix()).norm(), 1e-9) << key;
    EXPECT_LT((T.translation() - T_true.translation()).norm(), 1e-8) << key;
  }
}

TEST(ChordalInitialization, KeepsTheAnchorAndHelpsLm) {
  const TestProblem p = noisyLoop(30, 0.05);
  const Values init = initializeChordal(p.graph, p.initial, X(0));
  EXPECT_TRUE(init.at<SE3>(X(0)).isApprox(p.initial.at<SE3>(X(0))));
  EXPECT_LT(p.graph.error(init), p.graph.error(p.initial));
  const auto from_chordal = optimizeLevenbergMarquardt(p.graph, init);
  const auto from_odometry = optimizeLevenbergMarquardt(p.graph, p.initial);
  EXPECT_NEAR(from_chordal.summary.final_error, from_odometry.summary.final_error,
              1e-4 * from_odometry.summary.final_error);
}

TEST(ChordalInitialization, UnknownAnchorThrows) {
  const TestProblem p = noisyLoop(5, 0.0);
  EXPECT_THROW(initializeChordal(p.graph, p.initial, X(50)), KeyNotFound);
}

}  // namespace
}  // namespace lcl::backend::test
