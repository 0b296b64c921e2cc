#include "lcl/backend/marginals.hpp"

#include <gtest/gtest.h>

#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/exceptions.hpp"
#include "test_graphs.hpp"

namespace lcl::backend::test {
namespace {

using symbols::X;

TEST(Marginals, SinglePriorGivesItsCovariance) {
  Matrix6 A = Matrix6::Random();
  const Matrix6 covariance = A * A.transpose() + 0.1 * Matrix6::Identity();
  FactorGraph graph;
  // At the measured value the residual is zero, so Jr^-1 = I and H = Sigma^-1 exactly.
  const SE3 T(SO3::Exp(Vector3(0.3, -0.2, 1.0)), Vector3(1.0, 2.0, 3.0));
  graph.emplace<PriorFactor>(X(0), T, NoiseModel::FromCovariance(covariance));
  Values values;
  values.insert(X(0), T);
  const Marginals marginals(graph, values);
  EXPECT_TRUE(marginals.marginalCovariance(X(0)).isApprox(covariance, 1e-10));
}

/// Dense H = sum J^T J from the factors' own linearizations, in the order of `keys`.
MatrixX denseInformation(const FactorGraph& graph, const Values& values, const KeyVector& keys) {
  const int n = static_cast<int>(keys.size());
  MatrixX H = MatrixX::Zero(6 * n, 6 * n);
  for (const FactorPtr& factor : graph.factors()) {
    LinearizedFactor lin;
    factor->linearize(values, lin);
    MatrixX J = MatrixX::Zero(factor->dim(), 6 * n);
    for (std::size_t k = 0; k < factor->keys().size(); ++k) {
      const auto pos = std::find(keys.begin(), keys.end(), factor->keys()[k]) - keys.begin();
      J.middleCols(6 * pos, 6) = lin.jacobians[k];
    }
    H += J.transpose() * J;
  }
  return H;
}

TEST(Marginals, MatchDenseInverseOnASmallGraph) {
  const TestProblem p = noisyLoop(7, 0.05);
  const Values optimum = optimizeLevenbergMarquardt(p.graph, p.initial).values;
  const KeyVector keys = optimum.keys();
  const MatrixX covariance = denseInformation(p.graph, optimum, keys).inverse();
  const Marginals marginals(p.graph, optimum);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    EXPECT_TRUE(
        marginals.marginalCovariance(keys[k]).isApprox(covariance.block(6 * k, 6 * k, 6, 6), 1e-8))
        << keys[k];
  }
  // Joint blocks, in the requested (not sorted) order.
  const MatrixX joint = marginals.jointCovariance({X(5), X(2)});
  EXPECT_TRUE(joint.topRightCorner(6, 6).isApprox(covariance.block(30, 12, 6, 6), 1e-8));
  EXPECT_TRUE(joint.bottomRightCorner(6, 6).isApprox(covariance.block(12, 12, 6, 6), 1e-8));
}

TEST(Marginals, UncertaintyGrowsAwayFromThePrior) {
  const TestProblem p = noisyLoop(11, 0.02);
  const Marginals marginals(p.graph, p.initial);
  EXPECT_LT(marginals.marginalCovariance(X(1)).trace(), marginals.marginalCovariance(X(5)).trace());
}

TEST(Marginals, ErrorsNameTheKey) {
  const TestProblem p = noisyLoop(5, 0.02);
  const Marginals marginals(p.graph, p.initial);
  try {
    marginals.marginalCovariance(X(99));
    FAIL() << "no exception";
  } catch (const KeyNotFound& e) {
    EXPECT_NE(std::string(e.what()).find(X(99).toString()), std::string::npos) << e.what();
  }
  const TestProblem gauge_free = noisyLoop(5, 0.02, /*with_prior=*/false);
  try {
    Marginals(gauge_free.graph, gauge_free.initial);
    FAIL() << "no exception";
  } catch (const IndeterminantSystem& e) {
    EXPECT_NE(std::string(e.what()).find("prior"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lcl::backend::test
