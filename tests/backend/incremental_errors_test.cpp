// A bad update throws a typed lcl:: error and leaves the smoother exactly as it was.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>

#include "bad_factors.hpp"
#include "incremental_test_graphs.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

const NoiseModel kOdo = NoiseModel::Isotropic(6, 0.1);

class BadUpdate : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto g = testing::makeLoopGraph(30);
    smoother_.update(g.anchorsThenFactors(), g.initial);
    before_ = smoother_.estimate();
    error_before_ = smoother_.error();
    factors_before_ = smoother_.numFactors();
    for (Key key : before_.keys()) covariances_before_.push_back(smoother_.marginalCovariance(key));
  }

  /// The state is unchanged, and an ordinary update afterwards still works.
  void expectUnchangedAndUsable() {
    EXPECT_EQ(smoother_.numVariables(), before_.size());
    EXPECT_EQ(smoother_.numFactors(), factors_before_);
    EXPECT_EQ(smoother_.error(), error_before_);
    const Values now = smoother_.estimate();
    for (Key key : before_.keys()) {
      ASSERT_TRUE(now.at<SE3>(key).isApprox(before_.at<SE3>(key), 0.0)) << key;
    }
    // The factor itself is restored, not only the estimate.
    for (std::size_t k = 0; k < before_.size(); ++k) {
      ASSERT_EQ(smoother_.marginalCovariance(before_.keys()[k]), covariances_before_[k]) << k;
    }
    Values next;
    next.insert(Key(100), before_.at<SE3>(Key(29)));
    const UpdateResult result =
        smoother_.update({std::make_shared<BetweenFactor>(Key(29), Key(100), SE3(), kOdo)}, next);
    EXPECT_EQ(result.new_factor_ids.size(), 1u);
    EXPECT_EQ(smoother_.numVariables(), before_.size() + 1);
  }

  IncrementalSmoother smoother_;
  Values before_;
  double error_before_ = 0;
  std::size_t factors_before_ = 0;
  std::vector<MatrixX> covariances_before_;
};

TEST_F(BadUpdate, JacobianOfTheWrongShape) {
  // The blocks go into fixed 6x6 storage: the shape is checked before anything is written.
  EXPECT_THROW(smoother_.update({std::make_shared<testing::WrongShapePrior>(Key(4))}, Values()),
               InvalidArgument);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, FactorOnKeyWithoutValue) {
  EXPECT_THROW(
      smoother_.update({std::make_shared<BetweenFactor>(Key(3), Key(77), SE3(), kOdo)}, Values()),
      KeyNotFound);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, NewValueForExistingKey) {
  Values values;
  values.insert(Key(100), SE3());
  values.insert(Key(4), SE3());
  EXPECT_THROW(
      smoother_.update({std::make_shared<BetweenFactor>(Key(29), Key(100), SE3(), kOdo)}, values),
      DuplicateKey);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, RemovingUnknownFactorId) {
  EXPECT_THROW(smoother_.update({}, Values(), {12345}), InvalidArgument);
  EXPECT_THROW(smoother_.update({}, Values(), {0, 0}), InvalidArgument);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, NonFiniteMeasurement) {
  EXPECT_THROW(smoother_.update({std::make_shared<testing::NanPrior>(Key(5))}, Values()),
               NumericalError);
  // Behind a good factor of the same update, whose rank update the undo log takes back.
  EXPECT_THROW(smoother_.update({std::make_shared<PriorFactor>(Key(6), SE3(), kOdo),
                                 std::make_shared<testing::NanPrior>(Key(5))},
                                Values()),
               NumericalError);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, NullFactorAndRepeatedKey) {
  EXPECT_THROW(smoother_.update({nullptr}, Values()), InvalidArgument);
  EXPECT_THROW(
      smoother_.update({std::make_shared<BetweenFactor>(Key(2), Key(2), SE3(), kOdo)}, Values()),
      InvalidArgument);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, UnconstrainedNewVariableIsIndeterminant) {
  // Passes validation, fails in the factorization: the undo log restores everything, including
  // the factor added to x7 in the same call.
  Values values;
  values.insert(Key(200), SE3());
  try {
    smoother_.update({std::make_shared<PriorFactor>(Key(7), SE3(), kOdo)}, values);
    ADD_FAILURE() << "no exception";
  } catch (const IndeterminantSystem& e) {
    EXPECT_NE(std::string(e.what()).find(Key(200).toString()), std::string::npos) << e.what();
  }
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, RemovingTheAnchorIsIndeterminant) {
  // Factor 0 is the prior on x0: without it the graph has a gauge freedom.
  EXPECT_THROW(smoother_.update({}, Values(), {0}), IndeterminantSystem);
  expectUnchangedAndUsable();
}

/// A prior whose linearize() throws a non-lcl exception away from its first value (a user
/// factor calling a library that throws).
class FragilePrior final : public Factor {
 public:
  FragilePrior(Key key, const SE3& at)
      : Factor({key}),
        prior_(std::make_shared<PriorFactor>(key, at, NoiseModel::Isotropic(6, 1.0))),
        at_(at) {}
  int dim() const override { return 6; }
  double error(const Values& values) const override { return prior_->error(values); }
  void linearize(const Values& values, LinearizedFactor& out) const override {
    if (!values.at<SE3>(keys()[0]).isApprox(at_, 1e-12)) throw std::domain_error("fragile");
    prior_->linearize(values, out);
  }

 private:
  FactorPtr prior_;
  SE3 at_;
};

/// Relinearization every third update, and a reorder due as soon as the fill grows by 5 %.
IncrementalSmootherParams reorderingSoon() {
  IncrementalSmootherParams params;
  params.relinearize_skip = 3;
  params.fill_growth_for_reorder = 1.05;
  return params;
}

/// The graph's anchors and factors but its last one, the loop closure whose update then makes
/// a reorder due.
std::vector<FactorPtr> allButTheClosure(const testing::TestGraph& g) {
  std::vector<FactorPtr> first = g.anchors;
  first.insert(first.end(), g.factors.begin(), g.factors.end() - 1);
  return first;
}

TEST(IncrementalSmoother, ForeignExceptionInAReorderLeavesItToTheStep) {
  // The reorder that the loop closure makes due would move x20 before the next step: the
  // fragile factor throws there, after the update's undo log closed. The reorder must give up
  // cleanly, and the step must then throw under the log and leave everything as it was.
  const auto g = testing::makeLoopGraph(40, 3);
  IncrementalSmootherParams params = reorderingSoon();
  params.relinearize_threshold = 1e-9;
  IncrementalSmoother smoother(params);
  std::vector<FactorPtr> first = allButTheClosure(g);
  first.push_back(std::make_shared<FragilePrior>(Key(20), g.initial.at<SE3>(Key(20))));
  const FactorId fragile = smoother.update(first, g.initial).new_factor_ids.back();
  const UpdateResult closing = smoother.update({g.factors.back()}, Values());
  EXPECT_FALSE(closing.reordered);
  EXPECT_EQ(closing.variables_relinearized, 0u);
  const std::size_t factors = smoother.numFactors();
  const std::size_t blocks = smoother.numFactorBlocks();
  const Values before = smoother.estimate();
  const MatrixX covariance = smoother.marginalCovariance(Key(39));
  EXPECT_THROW(smoother.update({}, Values()), std::domain_error);
  EXPECT_EQ(smoother.numFactors(), factors);
  EXPECT_EQ(smoother.numFactorBlocks(), blocks);
  for (Key key : before.keys()) {
    ASSERT_TRUE(smoother.estimate<SE3>(key).isApprox(before.at<SE3>(key), 0.0)) << key;
  }
  EXPECT_EQ(smoother.marginalCovariance(Key(39)), covariance);
  // Anything the given-up reorder left in H or b would keep the settled state off the optimum.
  smoother.update({}, Values(), {fragile});
  for (int k = 0; k < 30; ++k) smoother.relinearizeAll();
  LevenbergMarquardtParams lm;
  lm.relative_error_tol = 1e-12;
  lm.absolute_error_tol = 1e-14;
  const Values optimum = optimizeLevenbergMarquardt(g.all(), g.initial, lm).values;
  for (Key key : optimum.keys()) {
    ASSERT_TRUE(smoother.estimate<SE3>(key).isApprox(optimum.at<SE3>(key), 1e-7)) << key;
  }
}

// relinearizeAll() moves x20, whose fragile factor then throws: under the undo log, so the
// state is as before, and once that factor is removed everything relinearizes.
TEST(IncrementalSmoother, AFailedRelinearizationOfEverythingLeavesTheStateUnchanged) {
  const auto g = testing::makeLoopGraph(40, 3);
  IncrementalSmoother smoother;
  std::vector<FactorPtr> first = g.anchorsThenFactors();
  first.push_back(std::make_shared<FragilePrior>(Key(20), g.initial.at<SE3>(Key(20))));
  const FactorId fragile = smoother.update(first, g.initial).new_factor_ids.back();
  const Values before = smoother.estimate();
  const double error = smoother.error();
  const MatrixX covariance = smoother.marginalCovariance(Key(39));
  EXPECT_THROW(smoother.relinearizeAll(), std::domain_error);
  EXPECT_EQ(smoother.error(), error);
  for (Key key : before.keys()) {
    ASSERT_TRUE(smoother.estimate<SE3>(key).isApprox(before.at<SE3>(key), 0.0)) << key;
  }
  EXPECT_EQ(smoother.marginalCovariance(Key(39)), covariance);
  smoother.update({}, Values(), {fragile});
  EXPECT_EQ(smoother.relinearizeAll().variables_relinearized, before.size());
}

/// A prior that counts its linearizations and throws from the `throw_from`-th on.
class CountingPrior final : public Factor {
 public:
  CountingPrior(Key key, const SE3& at, int* linearizations, int throw_from)
      : Factor({key}),
        prior_(std::make_shared<PriorFactor>(key, at, NoiseModel::Isotropic(6, 1.0))),
        linearizations_(linearizations),
        throw_from_(throw_from) {}
  int dim() const override { return 6; }
  double error(const Values& values) const override { return prior_->error(values); }
  void linearize(const Values& values, LinearizedFactor& out) const override {
    if (++*linearizations_ >= throw_from_) throw std::domain_error("rebuild");
    prior_->linearize(values, out);
  }

 private:
  FactorPtr prior_;
  int* linearizations_;
  int throw_from_;
};

TEST(IncrementalSmoother, AReorderRelinearizesOnlyTheFactorsOfMovedVariables) {
  // Without removed factors a reorder permutes H: the prior on x0, which does not move, is
  // linearized once only, when it is added.
  const auto g = testing::makeLoopGraph(40, 3);
  IncrementalSmoother smoother(reorderingSoon());
  int linearizations = 0;
  std::vector<FactorPtr> first = allButTheClosure(g);
  first.push_back(
      std::make_shared<CountingPrior>(Key(0), g.initial.at<SE3>(Key(0)), &linearizations, 100));
  smoother.update(first, g.initial);
  ASSERT_TRUE(smoother.update({g.factors.back()}, Values()).reordered);
  EXPECT_EQ(linearizations, 1);
}

TEST(IncrementalSmoother, AFailedReorderIsNotRetriedAtEveryStep) {
  // A removed factor makes the reorder rebuild H from every factor, and the prior on x0
  // throws at its second linearization (the first: when it was added).
  const auto g = testing::makeLoopGraph(40, 3);
  IncrementalSmoother smoother(reorderingSoon());
  int linearizations = 0;
  std::vector<FactorPtr> first = allButTheClosure(g);
  first.push_back(std::make_shared<PriorFactor>(Key(39), g.initial.at<SE3>(Key(39)), kOdo));
  first.push_back(
      std::make_shared<CountingPrior>(Key(0), g.initial.at<SE3>(Key(0)), &linearizations, 2));
  const FactorId spare = smoother.update(first, g.initial).new_factor_ids.end()[-2];
  const UpdateResult closing = smoother.update({g.factors.back()}, Values(), {spare});
  EXPECT_FALSE(closing.reordered);
  ASSERT_EQ(linearizations, 2);  // one rebuild tried and given up
  // Odometry alone barely grows the fill: three more steps, and no new rebuild.
  SE3 last = g.initial.at<SE3>(Key(39));
  const SE3 step = SE3::Exp((Vector6() << 0, 0, 0.01, 1, 0, 0).finished());
  for (int i = 40; i < 49; ++i) {
    Values next;
    last = last * step;
    next.insert(Key(i), last);
    EXPECT_FALSE(
        smoother.update({std::make_shared<BetweenFactor>(Key(i - 1), Key(i), step, kOdo)}, next)
            .reordered);
  }
  EXPECT_EQ(linearizations, 2);
}

// A failed update that had relinearized first: every linearization point and every block of H
// comes back, so a twin that never saw the failure stays bit-identical through later
// relinearizing updates (which take each factor out at its restored point).
TEST(IncrementalSmoother, AfterAFailedRelinearizingUpdateLaterUpdatesAreAsWithoutIt) {
  const auto g = testing::makeLoopGraph(40, 3);
  IncrementalSmootherParams params;
  params.relinearize_skip = 1;
  params.relinearize_threshold = 1e-9;
  IncrementalSmoother failed(params), twin(params), probe(params);
  for (IncrementalSmoother* smoother : {&failed, &twin, &probe}) {
    smoother->update(g.anchorsThenFactors(), g.initial);
  }
  // It passes the update's checks (which do not linearize) and throws when it is added,
  // after the step moved every variable and relinearized every factor.
  int linearizations = 0;
  const auto throwing =
      std::make_shared<CountingPrior>(Key(5), g.initial.at<SE3>(Key(5)), &linearizations, 1);
  // The step the failed update takes too:
  ASSERT_GT(probe.update({}, Values()).variables_relinearized, 30u);
  EXPECT_THROW(failed.update({throwing}, Values()), std::domain_error);
  for (int k = 0; k < 6; ++k) {
    failed.update({}, Values());
    twin.update({}, Values());
  }
  EXPECT_EQ(failed.error(), twin.error());
  for (Key key : twin.estimate().keys()) {
    ASSERT_TRUE(failed.estimate<SE3>(key).isApprox(twin.estimate<SE3>(key), 0.0)) << key;
  }
}

TEST(IncrementalSmoother, EstimateOfUnknownKeyOrWrongType) {
  IncrementalSmoother smoother;
  EXPECT_THROW(smoother.estimate<SE3>(Key(1)), KeyNotFound);
  EXPECT_THROW(smoother.marginalCovariance(Key(1)), KeyNotFound);
  Values values;
  values.insert(Key(1), SE3());
  smoother.update({std::make_shared<PriorFactor>(Key(1), SE3(), kOdo)}, values);
  try {
    smoother.estimate<SO3>(Key(1));
    FAIL() << "no exception";
  } catch (const TypeMismatch& e) {
    EXPECT_NE(std::string(e.what()).find(Key(1).toString() + " holds a SE3, read as a SO3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(smoother.estimate<SE3>(Key(1)).isApprox(SE3(), 1e-12));
  // update() with no arguments is one more step on what is there.
  EXPECT_NO_THROW(smoother.update());
  EXPECT_TRUE(smoother.estimate<SE3>(Key(1)).isApprox(SE3(), 1e-12));
}

}  // namespace
}  // namespace lcl::backend
