// The [translation; rotation] -> [omega; v] permutation of information matrices, and repair.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "lcl/core/exceptions.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/io/g2o.hpp"
#include "temp_dir.hpp"

namespace lcl::io {
namespace {

Matrix6 randomSymmetric(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Matrix6 M;
  for (int i = 0; i < 36; ++i) M(i) = normal(rng);
  return 0.5 * (M + M.transpose());  // exactly symmetric: a + b == b + a
}

TEST(G2oInformation, BlocksSwapAsTheTangentOrdersSay) {
  Matrix6 information_g2o = Vector6(1, 2, 3, 4, 5, 6).asDiagonal();  // tx ty tz rx ry rz
  information_g2o(0, 5) = information_g2o(5, 0) = 0.25;              // tx with rz
  const Matrix6 information_lcl = informationFromG2o(information_g2o);
  EXPECT_EQ(information_lcl.diagonal(), Vector6(4, 5, 6, 1, 2, 3));  // rx ry rz tx ty tz
  EXPECT_EQ(information_lcl(3, 2), 0.25);                            // tx with rz
  EXPECT_EQ(information_lcl(2, 3), 0.25);
  EXPECT_EQ(information_lcl.sum(), information_g2o.sum());
}

TEST(G2oInformation, RoundTripIsExact) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Matrix6 A = randomSymmetric(rng);
    EXPECT_EQ(informationToG2o(informationFromG2o(A)), A);
    EXPECT_EQ(informationFromG2o(informationToG2o(A)), A);
  }
}

// The permuted information, used by a BetweenFactor, weighs a translation error with the
// translation entries of the g2o matrix: error 0.1 m in x with g2o I_tx = 100 costs 0.5.
TEST(G2oInformation, FactorWeighsTranslationWithG2oTranslationEntries) {
  Matrix6 information_g2o = Vector6(100, 100, 100, 1, 1, 1).asDiagonal();
  G2oEdge edge{Key(0), Key(1), SE3(), informationFromG2o(information_g2o), 0};
  const std::vector<FactorPtr> factors = makeBetweenFactors({edge});
  ASSERT_EQ(factors.size(), 1u);
  Values values;
  values.insert(Key(0), SE3());
  values.insert(Key(1), SE3(SO3(), Vector3(0.1, 0, 0)));
  EXPECT_NEAR(factors[0]->error(values), 0.5 * 100 * 0.01, 1e-12);
  values.update(Key(1), SE3(SO3::Exp(Vector3(0.1, 0, 0)), Vector3::Zero()));
  EXPECT_NEAR(factors[0]->error(values), 0.5 * 1 * 0.01, 1e-12);
}

TEST(G2oInformation, MakeBetweenFactorsNamesTheEdgeOfABadMatrix) {
  G2oEdge edge{Key(2), Key(5), SE3(), -Matrix6::Identity(), 42};
  try {
    makeBetweenFactors({edge});
    FAIL() << "accepted a negative definite information";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("edge 2 -> 5 (line 42)"), std::string::npos) << e.what();
  }
}

TEST(G2oInformation, RepairRaisesSmallEigenvaluesToTheFloor) {
  std::mt19937 rng(3);
  const Eigen::Matrix<double, 6, 6> Q =
      Eigen::HouseholderQR<Matrix6>(randomSymmetric(rng)).householderQ();
  const Vector6 lambda(-2.0, 1e-9, 0.5, 3.0, 10.0, 100.0);
  Matrix6 A = Q * lambda.asDiagonal() * Q.transpose();
  A = 0.5 * (A + A.transpose());
  ASSERT_TRUE(repairInformation(A, 1e-6));
  const Vector6 repaired = Eigen::SelfAdjointEigenSolver<Matrix6>(A).eigenvalues();
  EXPECT_NEAR(repaired[0], 1e-4, 1e-10);  // -2 raised to 1e-6 * 100
  EXPECT_NEAR(repaired[1], 1e-4, 1e-10);  // 1e-9 raised as well
  EXPECT_NEAR(repaired[2], 0.5, 1e-12);
  EXPECT_NEAR(repaired[5], 100.0, 1e-12);
  EXPECT_EQ(A, A.transpose());
}

TEST(G2oInformation, RepairLeavesWellConditionedMatrixAlone) {
  Matrix6 A = Vector6(1, 2, 3, 4, 5, 6).asDiagonal();
  const Matrix6 before = A;
  EXPECT_FALSE(repairInformation(A, 1e-6));
  EXPECT_EQ(A, before);
  Matrix6 negative = -Matrix6::Identity();
  EXPECT_THROW(repairInformation(negative, 1e-6), NumericalError);
}

TEST(G2oInformation, ReaderRepairsOnlyWhenAskedAndCounts) {
  const testing::TempDir dir;
  // Edge 1: indefinite (entry -1); edge 2: positive but ill-conditioned (1e-9); edge 3: fine.
  const std::string path =
      dir.write("r.g2o",
                "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
                "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 -1 0 0 0 1 0 0 1 0 1\n"
                "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1e-9\n"
                "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  EXPECT_THROW(readG2o(path), ParseError);
  G2oReadOptions options;
  options.repair_information = true;
  const G2oGraph graph = readG2o(path, options);
  EXPECT_EQ(graph.repaired_edges, 2u);
  ASSERT_EQ(graph.edges.size(), 3u);
  EXPECT_NEAR(graph.edges[0].information(5, 5), 1e-6, 1e-15);  // g2o tz -> lcl v_z
  EXPECT_NEAR(graph.edges[1].information(2, 2), 1e-6, 1e-15);  // g2o rz -> lcl omega_z
  EXPECT_EQ(graph.edges[2].information, Matrix6::Identity());
  EXPECT_NO_THROW(makeBetweenFactors(graph.edges));
  options.repair_relative_floor = 0.0;
  EXPECT_THROW(readG2o(path, options), InvalidArgument);
}

}  // namespace
}  // namespace lcl::io
