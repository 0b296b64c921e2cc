// A bad update throws a typed lcl:: error and leaves the smoother exactly as it was.
#include <gtest/gtest.h>

#include <limits>

#include "incremental_test_graphs.hpp"
#include "lcl/backend/incremental_smoother.hpp"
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
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SE3 bad(SO3(), Vector3(nan, 0, 0));
  EXPECT_THROW(smoother_.update({std::make_shared<PriorFactor>(Key(5), bad, kOdo)}, Values()),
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
  EXPECT_THROW(smoother_.update({std::make_shared<PriorFactor>(Key(7), SE3(), kOdo)}, values),
               IndeterminantSystem);
  expectUnchangedAndUsable();
}

TEST_F(BadUpdate, RemovingTheAnchorIsIndeterminant) {
  // Factor 0 is the prior on x0: without it the graph has a gauge freedom.
  EXPECT_THROW(smoother_.update({}, Values(), {0}), IndeterminantSystem);
  expectUnchangedAndUsable();
}

TEST(IncrementalSmoother, EstimateOfUnknownKeyOrWrongType) {
  IncrementalSmoother smoother;
  EXPECT_THROW(smoother.estimate<SE3>(Key(1)), KeyNotFound);
  EXPECT_THROW(smoother.marginalCovariance(Key(1)), KeyNotFound);
  Values values;
  values.insert(Key(1), SE3());
  smoother.update({std::make_shared<PriorFactor>(Key(1), SE3(), kOdo)}, values);
  EXPECT_THROW(smoother.estimate<SO3>(Key(1)), TypeMismatch);
  EXPECT_TRUE(smoother.estimate<SE3>(Key(1)).isApprox(SE3(), 1e-12));
}

}  // namespace
}  // namespace lcl::backend
