// Every solver reaches the same optimum on the same graphs and fails the same way on bad ones.

#include <gtest/gtest.h>

#include "lcl/core/exceptions.hpp"
#include "lcl/testing/factor_testing.hpp"
#include "solver_kinds.hpp"
#include "test_graphs.hpp"

namespace lcl::backend::test {
namespace {

using symbols::X;

struct NamedProblem {
  std::string name;
  TestProblem problem;
};

std::vector<NamedProblem> smallProblems() {
  std::vector<NamedProblem> problems;
  TestProblem pose3example;
  EXPECT_TRUE(
      readG2o(std::string(LCL_BUNDLED_DATA_DIR) + "/posegraph/pose3example.g2o", pose3example));
  problems.push_back({"pose3example", std::move(pose3example)});
  problems.push_back({"noisy_loop", noisyLoop(20, 0.02)});
  problems.push_back({"grid", grid(4, 3, 2, 0.02)});
  problems.push_back({"robust_loop_closure", loopWithOutlier()});
  problems.push_back({"poses_and_landmarks", posesAndLandmarks()});
  return problems;
}

/// The optimum of another solver (LM for all but LM itself, GN for LM), so no comparison is
/// of a solver with itself.
OptimizationResult reference(SolverKind kind, const TestProblem& p) {
  const SolverKind other = kind == SolverKind::kLevenbergMarquardt
                               ? SolverKind::kGaussNewton
                               : SolverKind::kLevenbergMarquardt;
  return solve(other, p.graph, p.initial);
}

// The test graphs' landmark factor is itself right, so that agreement means a right optimum.
TEST(LandmarkFactor, JacobiansMatchNumerical) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    const LandmarkFactor factor(X(0), symbols::L(0), lcl::testing::randomVector<3>(rng, 20.0),
                                NoiseModel::Isotropic(3, 0.1));
    Values values;
    values.insert(X(0), lcl::testing::randomPose(rng, 100.0, 3.1));
    values.insert(symbols::L(0), Value(lcl::testing::randomVector<3>(rng, 100.0)));
    EXPECT_FACTOR_JACOBIANS_NEAR(factor, values, 1e-6);
  }
}

class BatchSolverTest : public ::testing::TestWithParam<SolverKind> {};

TEST_P(BatchSolverTest, ReachesTheSameOptimumOnSmallGraphs) {
  for (const NamedProblem& named : smallProblems()) {
    SCOPED_TRACE(named.name);
    const TestProblem& p = named.problem;
    const OptimizationResult expected = reference(GetParam(), p);
    const OptimizationResult result = solve(GetParam(), p.graph, p.initial);
    EXPECT_EQ(result.summary.termination, Termination::kConverged) << result.summary.message;
    EXPECT_LT(result.summary.final_error, result.summary.initial_error);
    EXPECT_NEAR(result.summary.final_error, p.graph.error(result.values), 1e-9);
    EXPECT_NEAR(result.summary.final_error, expected.summary.final_error,
                1e-7 * expected.summary.final_error + 1e-10);
    for (Key key : p.initial.keys()) {
      EXPECT_LT(localCoordinates(expected.values.valueAt(key), result.values.valueAt(key)).norm(),
                1e-5)
          << key;
    }
  }
}

TEST_P(BatchSolverTest, ReferenceIsStationary) {
  // A second solve from the optimum finds nothing left to gain.
  const TestProblem p = noisyLoop(20, 0.02);
  const OptimizationResult first = solve(GetParam(), p.graph, p.initial);
  const OptimizationResult again = solve(GetParam(), p.graph, first.values);
  EXPECT_NEAR(again.summary.final_error, first.summary.final_error,
              1e-8 * first.summary.final_error);
  EXPECT_LT(first.summary.final_error, 0.1 * first.summary.initial_error);
}

TEST_P(BatchSolverTest, GaugeFreeGraphThrowsNamingAVariable) {
  const TestProblem p = noisyLoop(10, 0.02, /*with_prior=*/false);
  try {
    solve(GetParam(), p.graph, p.initial);
    FAIL() << "expected IndeterminantSystem";
  } catch (const IndeterminantSystem& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("variable x"), std::string::npos) << message;
    EXPECT_NE(message.find("did you forget a prior?"), std::string::npos) << message;
  }
}

TEST_P(BatchSolverTest, UnconstrainedVariableThrowsNamingIt) {
  TestProblem p = noisyLoop(6, 0.02);
  p.initial.insert(X(42), SE3());
  try {
    solve(GetParam(), p.graph, p.initial);
    FAIL() << "expected IndeterminantSystem";
  } catch (const IndeterminantSystem& e) {
    EXPECT_NE(std::string(e.what()).find("x42"), std::string::npos) << e.what();
  }
}

TEST_P(BatchSolverTest, MissingKeyThrowsNamingIt) {
  TestProblem p = noisyLoop(6, 0.02);
  p.graph.emplace<BetweenFactor>(X(5), X(77), SE3(), NoiseModel::Isotropic(6, 0.1));
  try {
    solve(GetParam(), p.graph, p.initial);
    FAIL() << "expected KeyNotFound";
  } catch (const KeyNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("x77"), std::string::npos) << e.what();
  }
}

TEST_P(BatchSolverTest, RobustKernelRejectsTheWrongLoopClosure) {
  const TestProblem p = loopWithOutlier();
  const OptimizationResult result = solve(GetParam(), p.graph, p.initial);
  // Without the outlier the same loop's optimum keeps x3 -> x9 close to the truth (about
  // 10 m apart on the circle); the wrong closure asked for 2 m.
  const SE3 T_3_9 = result.values.at<SE3>(X(3)).between(result.values.at<SE3>(X(9)));
  EXPECT_GT(T_3_9.translation().norm(), 8.0);
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, BatchSolverTest,
                         ::testing::Values(SolverKind::kGaussNewton,
                                           SolverKind::kLevenbergMarquardt, SolverKind::kCeres,
                                           SolverKind::kIncremental),
                         [](const auto& param_info) { return nameOf(param_info.param); });

}  // namespace
}  // namespace lcl::backend::test
