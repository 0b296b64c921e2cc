// New factors added to L by rank updates give the factor that recomputing the columns gives:
// the same estimates and marginals after every update, with either ordering and with fill
// between old variables; a failing update after rank updates restores L exactly.
#include <gtest/gtest.h>

#include <string>

#include "incremental_test_graphs.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

using testing::makeLoopGraph;
using testing::maxPoseDifference;
using Insertion = IncrementalSmootherParams::FactorInsertion;
using Reordering = IncrementalSmootherParams::Reordering;

IncrementalSmootherParams paramsFor(Insertion insertion, Reordering reordering) {
  IncrementalSmootherParams params;
  params.factor_insertion = insertion;
  params.reordering = reordering;
  params.relinearize_skip = 1000000;  // never: every update may use rank updates
  params.wildfire_threshold = 0;
  params.fill_growth_for_reorder = 1.05;
  return params;
}

double maxCovarianceDifference(const IncrementalSmoother& a, const IncrementalSmoother& b,
                               Key key) {
  return (a.marginalCovariance(key) - b.marginalCovariance(key)).cwiseAbs().maxCoeff();
}

class RankUpdate : public ::testing::TestWithParam<Reordering> {};

TEST_P(RankUpdate, EqualsRecomputationAfterEveryUpdate) {
  const int n = 80;
  const auto g = makeLoopGraph(n, 4);
  IncrementalSmoother ranked(paramsFor(Insertion::kRankUpdate, GetParam()));
  IncrementalSmoother recomputed(paramsFor(Insertion::kRecompute, GetParam()));
  std::size_t rank_updates = 0;
  for (int i = 0; i < n; ++i) {
    auto [factors, values] = testing::vertexUpdate(g, i);
    const UpdateResult a = ranked.update(factors, values);
    const UpdateResult b = recomputed.update(factors, values);
    rank_updates += a.variables_rank_updated;
    EXPECT_EQ(b.variables_rank_updated, 0u);
    EXPECT_EQ(a.variables_reeliminated, b.variables_reeliminated) << "update " << i;
    ASSERT_LT(maxPoseDifference(ranked.estimate(), recomputed.estimate()), 1e-9) << "update " << i;
  }
  EXPECT_GT(rank_updates, static_cast<std::size_t>(n));

  // Factors between old variables far apart in the ordering: fill in old columns.
  const NoiseModel noise = NoiseModel::Isotropic(6, 0.3);
  const std::vector<FactorPtr> late = {
      std::make_shared<BetweenFactor>(
          Key(3), Key(60), g.initial.at<SE3>(Key(3)).between(g.initial.at<SE3>(Key(60))), noise),
      std::make_shared<PriorFactor>(Key(41), testing::circlePose(41, n), noise),
      std::make_shared<BetweenFactor>(Key(12), Key(33), SE3(), noise)};
  for (const FactorPtr& factor : late) {
    const UpdateResult a = ranked.update({factor}, Values());
    recomputed.update({factor}, Values());
    EXPECT_GT(a.variables_rank_updated, 0u);
    ASSERT_LT(maxPoseDifference(ranked.estimate(), recomputed.estimate()), 1e-9);
  }
  for (int i : {0, 3, 33, 60, n - 1}) {
    EXPECT_LT(maxCovarianceDifference(ranked, recomputed, Key(i)), 1e-10) << "x" << i;
  }
  EXPECT_NEAR(ranked.error(), recomputed.error(), 1e-9 * recomputed.error());
}

INSTANTIATE_TEST_SUITE_P(Orderings, RankUpdate,
                         ::testing::Values(Reordering::kNatural, Reordering::kConstrainedColamd,
                                           Reordering::kConstrainedMetis,
                                           Reordering::kCheaperConstrained),
                         testing::orderingName);

TEST(RankUpdate, CheaperChoiceEqualsRecomputation) {
  // On a grid 12 poses wide the rank update is the cheaper one for the factors to the row
  // behind; the choice must take both ways and still give the recomputed estimate.
  const int rows = 8, cols = 12;
  const auto g = testing::makeGridGraph(rows, cols);
  IncrementalSmoother chosen(paramsFor(Insertion::kCheaper, Reordering::kConstrainedColamd));
  IncrementalSmoother recomputed(paramsFor(Insertion::kRecompute, Reordering::kConstrainedColamd));
  int rank_updates = 0, recomputations = 0;
  for (int i = 0; i < rows * cols; ++i) {
    auto [factors, values] = testing::vertexUpdate(g, i);
    const UpdateResult a = chosen.update(factors, values);
    recomputed.update(factors, values);
    if (a.variables_rank_updated > 0) {
      ++rank_updates;
    } else if (a.variables_reeliminated > 1) {
      ++recomputations;
    }
    ASSERT_LT(maxPoseDifference(chosen.estimate(), recomputed.estimate()), 1e-9) << "update " << i;
  }
  EXPECT_GT(rank_updates, 0);
  EXPECT_GT(recomputations, 0);
}

TEST(RankUpdate, FailedUpdateRestoresTheFactorExactly) {
  const auto g = makeLoopGraph(30);
  const IncrementalSmootherParams params =
      paramsFor(Insertion::kRankUpdate, Reordering::kConstrainedColamd);
  IncrementalSmoother smoother(params);
  IncrementalSmoother twin(params);
  smoother.update(g.anchorsThenFactors(), g.initial);
  twin.update(g.anchorsThenFactors(), g.initial);
  const NoiseModel noise = NoiseModel::Isotropic(6, 0.2);
  const FactorPtr loop = std::make_shared<BetweenFactor>(Key(2), Key(25), SE3(), noise);

  // The loop closure is rank-updated into the old columns, then the new, unconstrained x200
  // makes the factorization fail: every rewritten column must come back.
  Values unconstrained;
  unconstrained.insert(Key(200), SE3());
  EXPECT_THROW(smoother.update({loop}, unconstrained), IndeterminantSystem);
  EXPECT_EQ(maxPoseDifference(smoother.estimate(), twin.estimate()), 0.0);
  EXPECT_EQ(maxCovarianceDifference(smoother, twin, Key(2)), 0.0);

  Values next;
  next.insert(Key(100), g.initial.at<SE3>(Key(29)));
  const std::vector<FactorPtr> good = {
      loop, std::make_shared<BetweenFactor>(Key(29), Key(100), SE3(), noise)};
  const UpdateResult a = smoother.update(good, next);
  const UpdateResult b = twin.update(good, next);
  EXPECT_GT(a.variables_rank_updated, 0u);
  EXPECT_EQ(a.variables_rank_updated, b.variables_rank_updated);
  EXPECT_EQ(maxPoseDifference(smoother.estimate(), twin.estimate()), 0.0);
  EXPECT_EQ(maxCovarianceDifference(smoother, twin, Key(25)), 0.0);
}

TEST(IncrementalSmootherParams, RecentVariablesLastIsValidated) {
  IncrementalSmootherParams params;
  params.recent_variables_last = 0;
  try {
    params.validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("recent_variables_last"), std::string::npos);
  }
}

}  // namespace
}  // namespace lcl::backend
