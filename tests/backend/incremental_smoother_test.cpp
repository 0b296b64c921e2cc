// The incremental smoother reaches the batch Levenberg-Marquardt optimum, with either ordering,
// after factor removal, and its marginals match the batch ones.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "incremental_test_graphs.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/backend/marginals.hpp"
#include "lcl/factors/loop_closure_factor.hpp"
#include "test_graphs.hpp"

namespace lcl::backend {
namespace {

using testing::makeLoopGraph;
using testing::maxPoseDifference;
using Reordering = IncrementalSmootherParams::Reordering;

IncrementalSmootherParams tightParams(Reordering reordering) {
  IncrementalSmootherParams params;
  params.reordering = reordering;
  params.relinearize_threshold = 1e-9;  // relinearize every variable that moves
  params.wildfire_threshold = 0;
  params.fill_growth_for_reorder = 1.05;  // reorder often in these small graphs
  return params;
}

Values batchOptimum(const FactorGraph& graph, const Values& initial) {
  LevenbergMarquardtParams params;
  params.relative_error_tol = 1e-12;
  params.absolute_error_tol = 1e-14;
  return optimizeLevenbergMarquardt(graph, initial, params).values;
}

/// A few updates without new factors: Gauss-Newton steps at the relinearized point.
void converge(IncrementalSmoother& smoother) {
  for (int k = 0; k < 5; ++k) smoother.update({}, Values());
}

class IncrementalOrdering : public ::testing::TestWithParam<Reordering> {};

TEST_P(IncrementalOrdering, ReplayReachesBatchOptimum) {
  const auto g = makeLoopGraph(60);
  const Values optimum = batchOptimum(g.all(), g.initial);
  ReplayResult replay =
      replayIncrementally(g.factors, g.initial, g.anchors, tightParams(GetParam()));
  EXPECT_EQ(replay.values.size(), g.initial.size());
  EXPECT_EQ(replay.update_ms.size(), g.initial.size());
  // Replay with relinearization of every moving variable is already near the optimum.
  EXPECT_NEAR(replay.final_error, g.all().error(optimum), 1e-3 * g.all().error(optimum));
}

TEST_P(IncrementalOrdering, ConvergedEstimateEqualsBatchOptimum) {
  const auto g = makeLoopGraph(80, 11);
  const Values optimum = batchOptimum(g.all(), g.initial);
  IncrementalSmoother smoother(tightParams(GetParam()));
  // All at once is legal too.
  smoother.update(g.anchorsThenFactors(), g.initial);
  converge(smoother);
  EXPECT_LT(maxPoseDifference(smoother.estimate(), optimum), 1e-6);
  EXPECT_NEAR(smoother.error(), g.all().error(optimum), 1e-8);
  EXPECT_EQ(smoother.numVariables(), g.initial.size());
  EXPECT_EQ(smoother.numFactors(), g.factors.size() + 1);
}

TEST_P(IncrementalOrdering, MarginalsMatchBatch) {
  const auto g = makeLoopGraph(40, 3);
  IncrementalSmoother smoother(tightParams(GetParam()));
  smoother.update(g.anchorsThenFactors(), g.initial);
  converge(smoother);
  const Values estimate = smoother.estimate();
  // The smoother's marginals are at its linearization point; after convergence that equals the
  // estimate up to the (zero) delta.
  const Marginals marginals(g.all(), estimate);
  for (int i : {0, 13, 27, 39}) {
    const MatrixX expected = marginals.marginalCovariance(Key(i));
    const MatrixX actual = smoother.marginalCovariance(Key(i));
    EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm()) << "x" << i;
  }
}

// Landmarks (3-dimensional variables in the smoother's 6x6 block storage) beside poses: the
// same optimum as batch and, at it, the same marginals for both kinds of variable.
TEST_P(IncrementalOrdering, LandmarksBesidePosesMatchBatch) {
  const test::TestProblem p = test::posesAndLandmarks();
  IncrementalSmoother smoother(tightParams(GetParam()));
  smoother.update(p.graph.factors(), p.initial);
  converge(smoother);
  const Values estimate = smoother.estimate();
  const Values optimum = batchOptimum(p.graph, p.initial);
  for (const Key key : p.initial.keys()) {
    EXPECT_LT(localCoordinates(optimum.valueAt(key), estimate.valueAt(key)).norm(), 1e-6) << key;
  }
  const Marginals marginals(p.graph, estimate);
  for (const Key key : {symbols::X(2), symbols::L(0), symbols::L(5)}) {
    const MatrixX expected = marginals.marginalCovariance(key);
    const MatrixX actual = smoother.marginalCovariance(key);
    ASSERT_EQ(actual.rows(), expected.rows()) << key;
    EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm()) << key;
  }
  EXPECT_EQ(smoother.marginalCovariance(symbols::L(0)).rows(), 3);
}

TEST_P(IncrementalOrdering, RemovedPriorEqualsBatchWithoutIt) {
  auto g = makeLoopGraph(50, 5);
  // A wrong absolute prior (an SCR fix 2 m off) on x20, retracted later.
  const SE3 wrong =
      testing::circlePose(20, 50) * SE3::Exp((Vector6() << 0, 0, 0.2, 2, 0, 0).finished());
  const FactorPtr scr =
      std::make_shared<PriorFactor>(Key(20), wrong, NoiseModel::Isotropic(6, 0.5));
  IncrementalSmoother smoother(tightParams(GetParam()));
  const UpdateResult first = smoother.update(g.anchorsThenFactors(), g.initial);
  const UpdateResult added = smoother.update({scr}, Values());
  ASSERT_EQ(first.new_factor_ids.size(), g.factors.size() + 1);
  ASSERT_EQ(added.new_factor_ids.size(), 1u);
  converge(smoother);
  const FactorGraph without = g.all();
  FactorGraph with = without;
  with.add(scr);
  EXPECT_LT(maxPoseDifference(smoother.estimate(), batchOptimum(with, g.initial)), 1e-6);

  smoother.update({}, Values(), {added.new_factor_ids[0]});
  converge(smoother);
  EXPECT_EQ(smoother.numFactors(), without.size());
  EXPECT_LT(maxPoseDifference(smoother.estimate(), batchOptimum(without, g.initial)), 1e-6);
  EXPECT_THROW(smoother.factor(added.new_factor_ids[0]), InvalidArgument);
}

INSTANTIATE_TEST_SUITE_P(Orderings, IncrementalOrdering,
                         ::testing::Values(Reordering::kNatural, Reordering::kConstrainedColamd,
                                           Reordering::kConstrainedMetis,
                                           Reordering::kCheaperConstrained),
                         testing::orderingName);

TEST(IncrementalSmoother, ReorderAfterARemovedLoopClosureEqualsBatchWithoutIt) {
  // A wrong loop closure, removed, then reorders: the optimum is the one without it.
  const int n = 70;
  const auto g = makeLoopGraph(n, 9);
  const FactorPtr wrong =
      std::make_shared<BetweenFactor>(Key(5), Key(35), SE3(), NoiseModel::Isotropic(6, 0.2));
  IncrementalSmoother smoother(tightParams(Reordering::kConstrainedColamd));
  FactorId wrong_id = 0;
  int reorders_after_removal = 0;
  for (int i = 0; i < n; ++i) {
    auto [factors, values] = testing::vertexUpdate(g, i);
    if (i == 35) factors.push_back(wrong);
    const UpdateResult result = smoother.update(
        factors, values, i == 45 ? std::vector<FactorId>{wrong_id} : std::vector<FactorId>{});
    if (i == 35) wrong_id = result.new_factor_ids.back();
    if (i >= 45 && result.reordered) ++reorders_after_removal;
  }
  EXPECT_GE(reorders_after_removal, 1);
  converge(smoother);
  EXPECT_LT(maxPoseDifference(smoother.estimate(), batchOptimum(g.all(), g.initial)), 1e-6);
}

TEST(IncrementalSmoother, ReorderWaitsForARelinearizationStepAndMakesItsMoves) {
  const int n = 90, skip = 5;
  const auto g = makeLoopGraph(n, 5);
  IncrementalSmootherParams params = tightParams(Reordering::kConstrainedColamd);
  params.relinearize_threshold = 1e-3;
  params.relinearize_skip = skip;
  IncrementalSmoother reordering(params);
  params.reordering = Reordering::kNatural;
  IncrementalSmoother natural(params);
  int reorders = 0, reorders_relinearizing = 0;
  for (int i = 0; i < n; ++i) {
    auto [factors, values] = testing::vertexUpdate(g, i);
    const UpdateResult a = reordering.update(factors, values);
    natural.update(factors, values);
    if (!a.reordered) continue;
    ++reorders;
    EXPECT_EQ(a.variables_reeliminated, reordering.numVariables()) << "rebuilt in full";
    if (a.variables_relinearized > 0) ++reorders_relinearizing;
    EXPECT_EQ((i + 2) % skip, 0) << "update " << i + 1 << " of a relinearization step";
  }
  EXPECT_GE(reorders, 3);
  EXPECT_GE(reorders_relinearizing, 2);
  for (int k = 0; k < 4 * skip; ++k) {
    reordering.update({}, Values());
    natural.update({}, Values());
  }
  EXPECT_LT(maxPoseDifference(reordering.estimate(), natural.estimate()), 1e-8);
  EXPECT_NEAR(reordering.error(), natural.error(), 1e-9 * natural.error());
}

TEST(IncrementalSmoother, ReordersAmongPosesAndLandmarksMatchTheNaturalOrdering) {
  // Reorders permute H between 6- and 3-dimensional variables (blocks transposed when two
  // swap) and move linearization points; the result is that of the ordering never changed.
  const int n = 80;
  const auto g = makeLoopGraph(n, 5);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  const NoiseModel seen_noise = NoiseModel::Diagonal(Vector3(0.05, 0.05, 0.1));
  IncrementalSmootherParams params = tightParams(Reordering::kConstrainedColamd);
  params.relinearize_skip = 3;
  params.fill_growth_for_reorder = 1.02;
  IncrementalSmoother reordering(params);
  params.reordering = Reordering::kNatural;
  IncrementalSmoother natural(params);
  int reorders_moving = 0;
  for (int i = 0; i < n; ++i) {
    auto [factors, values] = testing::vertexUpdate(g, i);
    // Landmark j sits beside pose 4j; poses 4j..4j+2 see it, and pose 4j+37 again.
    for (int j = 0; 4 * j + 2 < n; ++j) {
      if (i != 4 * j && i != 4 * j + 1 && i != 4 * j + 2 && i != 4 * j + 37) continue;
      const Vector3 p_world = testing::circlePose(4 * j, n).translation() + Vector3(0.5, -0.3, 1);
      const Vector3 p_body = testing::circlePose(i, n).inverse() * p_world;
      factors.push_back(std::make_shared<test::LandmarkFactor>(
          Key(i), symbols::L(j), p_body + Vector3(noise(rng), noise(rng), noise(rng)), seen_noise));
      if (i == 4 * j) values.insert(symbols::L(j), Value(Vector3(p_world + Vector3(0.3, 0, 0))));
    }
    const UpdateResult result = reordering.update(factors, values);
    natural.update(factors, values);
    if (result.reordered && result.variables_relinearized > 0) ++reorders_moving;
  }
  EXPECT_GE(reorders_moving, 2);
  for (int k = 0; k < 20; ++k) {  // Gauss-Newton steps, every third update
    reordering.update({}, Values());
    natural.update({}, Values());
  }
  EXPECT_NEAR(reordering.error(), natural.error(), 1e-9 * natural.error());
  const Values a = reordering.estimate(), b = natural.estimate();
  for (Key key : a.keys()) {
    EXPECT_LT(localCoordinates(a.valueAt(key), b.valueAt(key)).cwiseAbs().maxCoeff(), 1e-8) << key;
  }
}

TEST(IncrementalSmoother, VariablesRelinearizedCountsEachVariableOnce) {
  // Relinearizing every update, the closure's update moves its candidates, and the reorder it
  // makes due moves the next step's candidates: some variables twice, counted once.
  const auto g = makeLoopGraph(40, 3);
  IncrementalSmoother smoother(tightParams(Reordering::kConstrainedColamd));
  std::vector<FactorPtr> first = g.anchors;
  first.insert(first.end(), g.factors.begin(), g.factors.end() - 1);
  smoother.update(first, g.initial);
  const UpdateResult closing = smoother.update({g.factors.back()}, Values());
  EXPECT_TRUE(closing.reordered);
  EXPECT_GT(closing.variables_relinearized, 0u);
  EXPECT_LE(closing.variables_relinearized, smoother.numVariables());
}

// Thresholds per key symbol: a symbol given a huge threshold never moves its linearization
// point, one given a tiny one moves, whatever the scalar threshold says.
TEST(IncrementalSmoother, RelinearizationThresholdsPerKeySymbol) {
  const test::TestProblem p = test::posesAndLandmarks();  // 6 poses 'x', 8 landmarks 'l'
  const auto first_step_moves = [&p](const IncrementalSmootherParams& params) {
    IncrementalSmoother smoother(params);
    smoother.update(p.graph.factors(), p.initial);
    return smoother.update().variables_relinearized;
  };
  IncrementalSmootherParams params;
  params.relinearize_threshold = 1e-9;
  EXPECT_EQ(first_step_moves(params), 14u);  // every variable starts off its optimum
  params.relinearize_thresholds['x'] = Vector6::Constant(1e9);
  EXPECT_EQ(first_step_moves(params), 8u);  // the landmarks only
  params.relinearize_threshold = 1e9;
  params.relinearize_thresholds = {{'x', Vector6::Constant(1e-9)}};
  EXPECT_EQ(first_step_moves(params), 6u);  // the poses only
  // Rotation entries of the poses huge, translations tiny: the poses still move (by translation).
  params.relinearize_thresholds = {
      {'x', (Vector6() << 1e9, 1e9, 1e9, 1e-9, 1e-9, 1e-9).finished()}};
  EXPECT_EQ(first_step_moves(params), 6u);

  params.relinearize_threshold = 1e-9;
  params.relinearize_thresholds['l'] = Vector3::Constant(1e9);
  params.relinearize_thresholds['x'] = Vector6::Constant(1e9);
  IncrementalSmoother none(params);
  none.update(p.graph.factors(), p.initial);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(none.update().variables_relinearized, 0u);

  // A vector of the wrong size for a variable of its symbol: rejected, nothing added.
  params.relinearize_thresholds['l'] = Vector6::Constant(0.1);
  IncrementalSmoother mismatched(params);
  try {
    mismatched.update(p.graph.factors(), p.initial);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(
        std::string(e.what()).find("has 3 tangent entries, its relinearize_thresholds have 6"),
        std::string::npos)
        << e.what();
  }
  EXPECT_EQ(mismatched.numVariables(), 0u);
}

TEST(IncrementalSmoother, MarginalOfChainMatchesClosedForm) {
  // Prior sigma 0.1 on x0, exact odometry with sigma 0.2 at identity: Sigma1 = Sigma0 + Sigma01.
  IncrementalSmoother smoother;
  Values values;
  values.insert(Key(0), SE3());
  values.insert(Key(1), SE3());
  smoother.update(
      {std::make_shared<PriorFactor>(Key(0), SE3(), NoiseModel::Isotropic(6, 0.1)),
       std::make_shared<BetweenFactor>(Key(0), Key(1), SE3(), NoiseModel::Isotropic(6, 0.2))},
      values);
  EXPECT_TRUE(smoother.marginalCovariance(Key(0)).isApprox(0.01 * Matrix6::Identity(), 1e-12));
  EXPECT_TRUE(smoother.marginalCovariance(Key(1)).isApprox(0.05 * Matrix6::Identity(), 1e-12));
}

TEST(IncrementalSmoother, DefaultParamsReachOptimumWithinTolerance) {
  const auto g = makeLoopGraph(100, 9);
  const Values optimum = batchOptimum(g.all(), g.initial);
  const ReplayResult replay = replayIncrementally(g.factors, g.initial, g.anchors);
  EXPECT_LT(replay.final_error, 1.01 * g.all().error(optimum) + 1e-6);
}

// A circle of noisy odometry closed by one robust (Cauchy) loop closure, added last with the
// drift as its residual: at that linearization it is down-weighted, its correction stays under
// the relinearization threshold, and updates alone keep that weight. relinearizeAll() steps
// re-weight it and reach the batch optimum.
TEST(IncrementalSmoother, RelinearizingEverythingReachesTheBatchOptimumOfARobustGraph) {
  const int n = 60;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  const NoiseModel odo =
      NoiseModel::Diagonal((Vector6() << 0.01, 0.01, 0.01, 0.05, 0.05, 0.05).finished());
  auto truth = [&](int i) {
    const double a = 2.0 * 3.14159265358979 * i / n;
    return SE3(SO3::Exp(Vector3(0, 0, a + 1.5707963267949)),
               Vector3(20 * std::cos(a), 20 * std::sin(a), 0));
  };
  FactorGraph graph;
  Values initial;
  IncrementalSmoother smoother;  // default params: threshold 0.1
  for (int i = 0; i < n; ++i) {
    std::vector<FactorPtr> factors;
    if (i == 0) {
      factors.push_back(
          std::make_shared<PriorFactor>(Key(0), truth(0), NoiseModel::Isotropic(6, 1e-3)));
      initial.insert(Key(0), truth(0));
    } else {
      Vector6 xi;
      for (int e = 0; e < 6; ++e) xi[e] = noise(rng) * (e < 3 ? 0.01 : 0.05);
      const SE3 meas = truth(i - 1).between(truth(i)) * SE3::Exp(xi);
      factors.push_back(std::make_shared<BetweenFactor>(Key(i - 1), Key(i), meas, odo));
      initial.insert(Key(i), initial.at<SE3>(Key(i - 1)) * meas);
    }
    if (i == n - 1) {
      factors.push_back(std::make_shared<LoopClosureFactor>(Key(n - 1), Key(0),
                                                            truth(n - 1).between(truth(0)), odo));
    }
    Values value;
    value.insert(Key(i), initial.valueAt(Key(i)));
    for (const FactorPtr& f : factors) graph.add(f);
    smoother.update(factors, value);
  }
  for (int k = 0; k < 20; ++k) smoother.update();
  const double optimum = graph.error(batchOptimum(graph, initial));
  EXPECT_GT(smoother.error(), 1.2 * optimum) << "updates alone reached the optimum";
  double previous = smoother.error();
  for (int k = 0; k < 30; ++k) {
    const UpdateResult step = smoother.relinearizeAll();
    EXPECT_EQ(step.variables_relinearized, static_cast<std::size_t>(n)) << "step " << k;
    const double error = smoother.error();
    if (std::abs(previous - error) < 1e-12 * optimum) break;
    previous = error;
  }
  EXPECT_NEAR(smoother.error(), optimum, 1e-9 * optimum);
  EXPECT_LT(maxPoseDifference(smoother.estimate(), batchOptimum(graph, initial)), 1e-6);
}

// The replay with settle steps ends at the batch optimum on a graph where it stops above it.
TEST(IncrementalSmoother, SettleStepsTakeTheReplayToTheBatchOptimum) {
  const auto g = makeLoopGraph(100, 9);
  const double optimum = g.all().error(batchOptimum(g.all(), g.initial));
  const ReplayResult plain = replayIncrementally(g.factors, g.initial, g.anchors);
  EXPECT_GT(plain.final_error, optimum * (1 + 1e-6));
  const ReplayResult settled = replayIncrementally(g.factors, g.initial, g.anchors, {}, 20);
  EXPECT_TRUE(settled.settled);
  EXPECT_GE(settled.settle_updates, 1);
  EXPECT_NEAR(settled.final_error, optimum, 1e-9 * optimum);

  // The same graph 100 km away settles too (the test is relative to the coordinates' size).
  const SE3 far(SO3(), Vector3(1e5, -2e5, 30));
  Values shifted;
  for (Key key : g.initial.keys()) shifted.insert(key, far * g.initial.at<SE3>(key));
  const std::vector<FactorPtr> anchor = {std::make_shared<PriorFactor>(
      Key(0), far * testing::circlePose(0, 100), NoiseModel::Isotropic(6, 1e-3))};
  const ReplayResult away = replayIncrementally(g.factors, shifted, anchor, {}, 20);
  EXPECT_TRUE(away.settled) << away.settle_updates << " steps";
  EXPECT_NEAR(away.final_error, optimum, 1e-6 * optimum);
}

TEST(IncrementalSmoother, ReplayPlacesAVertexWithOnlyLaterNeighbours) {
  // x12's only factors go to x13 and x14 (cubicle.g2o has such a vertex): its own update is
  // empty and it enters with x13's, which also has a factor to x11.
  auto g = makeLoopGraph(40, 6);
  std::vector<FactorPtr> factors;
  for (const FactorPtr& f : g.factors) {
    const KeyVector& keys = f->keys();
    const bool from_earlier_to_12 = (keys[0] == Key(12) && keys[1].index() < 12) ||
                                    (keys[1] == Key(12) && keys[0].index() < 12);
    if (!from_earlier_to_12) factors.push_back(f);
  }
  const NoiseModel noise = NoiseModel::Isotropic(6, 0.1);
  for (const auto& [a, b] : {std::pair{12, 14}, std::pair{11, 13}}) {
    factors.push_back(std::make_shared<BetweenFactor>(
        Key(a), Key(b), testing::circlePose(a, 40).between(testing::circlePose(b, 40)), noise));
  }
  FactorGraph graph;
  for (const auto& f : g.anchors) graph.add(f);
  for (const auto& f : factors) graph.add(f);
  const ReplayResult replay = replayIncrementally(factors, g.initial, g.anchors,
                                                  tightParams(Reordering::kConstrainedColamd));
  EXPECT_EQ(replay.update_ms.size(), g.initial.size());
  EXPECT_EQ(replay.values.size(), g.initial.size());
  const Values optimum = batchOptimum(graph, g.initial);
  EXPECT_NEAR(replay.final_error, graph.error(optimum), 1e-3 * graph.error(optimum));
}

TEST(IncrementalSmootherParams, ValidateNamesTheField) {
  IncrementalSmootherParams params;
  params.relinearize_skip = 0;
  try {
    params.validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("relinearize_skip"), std::string::npos);
  }
  params = {};
  params.wildfire_threshold = -1;
  EXPECT_THROW(IncrementalSmoother{params}, InvalidArgument);
  for (const VectorX& bad :
       {VectorX(), VectorX(Vector3(0.1, 0.0, 0.1)), VectorX(VectorX::Constant(7, 0.1))}) {
    params = {};
    params.relinearize_thresholds['x'] = bad;
    try {
      params.validate();
      ADD_FAILURE() << "expected InvalidArgument for " << bad.transpose();
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("relinearize_thresholds['x']"), std::string::npos)
          << e.what();
    }
  }
}

TEST(IncrementalSmoother, OnLongLoopsNestedDissectionChangesFewerColumns) {
  // Three laps of a circle, each pose tied to the one a lap before (a parking garage's levels):
  // its loops span 150 poses, where nested dissection keeps the elimination tree shallow and
  // the fill low as poses are appended, so it also reorders less often than minimum degree.
  const int lap = 150, n = 3 * lap;
  const NoiseModel noise = NoiseModel::Isotropic(6, 0.1);
  const auto pose = [&](int i) { return testing::circlePose(i % lap, lap); };
  std::mt19937 rng(4);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto measured = [&](const SE3& truth) {
    Vector6 xi;
    for (int e = 0; e < 6; ++e) xi[e] = 0.02 * unit(rng);
    return truth * SE3::Exp(xi);
  };
  std::vector<FactorPtr> factors{std::make_shared<PriorFactor>(Key(0), pose(0), noise)};
  for (int i = 1; i < n; ++i) {
    factors.push_back(std::make_shared<BetweenFactor>(
        Key(i - 1), Key(i), measured(pose(i - 1).between(pose(i))), noise));
    if (i >= lap) {
      factors.push_back(
          std::make_shared<BetweenFactor>(Key(i - lap), Key(i), measured(SE3()), noise));
    }
  }
  IncrementalSmootherParams params;
  params.relinearize_threshold = 10.0;  // the ordering alone decides the work
  params.wildfire_threshold = 0;        // and every delta is exact
  std::vector<std::size_t> changed, reorders;
  std::vector<Values> estimates;
  for (Reordering reordering : {Reordering::kConstrainedColamd, Reordering::kConstrainedMetis,
                                Reordering::kCheaperConstrained}) {
    params.reordering = reordering;
    IncrementalSmoother smoother(params);
    std::size_t columns = 0, reordered = 0;
    for (int i = 0, next = 0; i < n; ++i) {
      std::vector<FactorPtr> update;
      // Every factor whose newest variable is x_i: the prior, odometry and the loop closure.
      for (; next < static_cast<int>(factors.size()) &&
             static_cast<int>(factors[next]->keys().back().index()) == i;
           ++next) {
        update.push_back(factors[next]);
      }
      Values values;
      values.insert(Key(i), pose(i));
      const UpdateResult result = smoother.update(update, values);
      columns += result.variables_reeliminated;
      reordered += result.reordered ? 1 : 0;
    }
    changed.push_back(columns);
    reorders.push_back(reordered);
    estimates.push_back(smoother.estimate());
  }
  // Measured: 62393, 17778 and 46615 columns; 188, 29 and 110 reorders. The choice predicts
  // from the factors since the last ordering and does not foresee how soon the fill calls for
  // the next one.
  EXPECT_LT(3 * changed[1], changed[0]);
  EXPECT_LT(changed[2], changed[0]);
  EXPECT_LT(3 * reorders[1], reorders[0]);
  // The same linear system in each ordering: the same estimate up to rounding.
  EXPECT_LT(maxPoseDifference(estimates[0], estimates[1]), 1e-8);
  EXPECT_LT(maxPoseDifference(estimates[0], estimates[2]), 1e-8);
}

}  // namespace
}  // namespace lcl::backend
