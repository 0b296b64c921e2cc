// The smoother's 6x6 block kernels: each AVX2 + FMA version against the Eigen one, at small,
// unit and large entries; the dispatchers compute the same.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "../../backend/src/block_kernels.hpp"

namespace lcl::backend::kernels {
namespace {

Matrix6 randomBlock(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Matrix6 M;
  for (int e = 0; e < 36; ++e) M.data()[e] = u(rng);
  return M;
}

TEST(BlockKernels, Avx2ProductMatchesEigen) {
  if (!hasAvx2Fma()) GTEST_SKIP() << "this processor has no AVX2 + FMA";
  std::mt19937 rng(11);
  for (double scale : {1e-3, 1.0, 1e4}) {
    for (int trial = 0; trial < 100; ++trial) {
      const Matrix6 A = randomBlock(rng, scale), B = randomBlock(rng, scale);
      const Matrix6 C0 = randomBlock(rng, scale * scale);
      Matrix6 expected = C0, actual = C0;
      subtractProductTransposedGeneric(A, B, expected);
      subtractProductTransposedAvx2(A, B, actual);
      // FMA rounds once per term where Eigen rounds twice: equal to a few ulps of the terms.
      EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-14 * 6 * scale * scale)
          << "scale " << scale;
    }
  }
}

TEST(BlockKernels, Avx2SetProductMatchesEigen) {
  if (!hasAvx2Fma()) GTEST_SKIP() << "this processor has no AVX2 + FMA";
  std::mt19937 rng(13);
  for (double scale : {1e-3, 1.0, 1e4}) {
    for (int trial = 0; trial < 100; ++trial) {
      const Matrix6 A = randomBlock(rng, scale), B = randomBlock(rng, scale);
      Matrix6 actual = randomBlock(rng, 1.0);  // overwritten, not accumulated into
      productTransposedAvx2(A, B, actual);
      const Matrix6 expected = A * B.transpose();
      EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-14 * 6 * scale * scale)
          << "scale " << scale;
    }
  }
}

TEST(BlockKernels, Avx2RotationMatchesEigen) {
  if (!hasAvx2Fma()) GTEST_SKIP() << "this processor has no AVX2 + FMA";
  std::mt19937 rng(3);
  for (double scale : {1e-3, 1.0, 1e4}) {
    const Matrix6 A = randomBlock(rng, scale), B = randomBlock(rng, scale);
    Matrix12 Q;
    for (int e = 0; e < 144; ++e) Q.data()[e] = std::uniform_real_distribution<double>(-1, 1)(rng);
    for (const auto& [a, b] :
         {std::pair{&A, &B}, std::pair{&A, static_cast<const Matrix6*>(nullptr)},
          std::pair{static_cast<const Matrix6*>(nullptr), &B}}) {
      Matrix6 expected_A, expected_B, actual_A, actual_B;
      rotatePairGeneric(a, b, Q, expected_A, expected_B);
      rotatePairAvx2(a, b, Q, actual_A, actual_B);
      EXPECT_LE((actual_A - expected_A).cwiseAbs().maxCoeff(), 1e-14 * 12 * scale);
      EXPECT_LE((actual_B - expected_B).cwiseAbs().maxCoeff(), 1e-14 * 12 * scale);
    }
  }
}

TEST(BlockKernels, Avx2GatherMatchesEigen) {
  if (!hasAvx2Fma()) GTEST_SKIP() << "this processor has no AVX2 + FMA";
  std::mt19937 rng(8);
  for (double scale : {1e-3, 1.0, 1e4}) {
    std::vector<Matrix6> blocks;
    std::vector<Vector6> x(9);
    for (Vector6& v : x) v = randomBlock(rng, scale).col(0);
    for (int q = 0; q < 5; ++q) blocks.push_back(randomBlock(rng, scale));
    const std::vector<int> rows = {8, 2, 5, 2, 0};
    Vector6 expected = randomBlock(rng, scale * scale).col(1);
    Vector6 actual = expected;
    subtractTransposedGatherGeneric(blocks.data(), rows.data(), rows.size(), x.data(), expected);
    subtractTransposedGatherAvx2(blocks.data(), rows.data(), rows.size(), x.data(), actual);
    EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-14 * 30 * scale * scale);
  }
}

TEST(BlockKernels, ColumnTransformIsOrthogonalAndTriangularizes) {
  std::mt19937 rng(5);
  for (double scale : {1e-3, 1.0, 1e3}) {
    for (int trial = 0; trial < 50; ++trial) {
      Matrix6 L_jj = randomBlock(rng, scale).triangularView<Eigen::Lower>();
      for (int e = 0; e < 6; ++e) L_jj(e, e) = std::abs(L_jj(e, e)) + 0.1 * scale;
      // Some W with zero columns (a residual shorter than 6 is padded with them).
      Matrix6 W_j = randomBlock(rng, scale);
      if (trial % 5 == 0) W_j.rightCols<2>().setZero();
      if (trial % 7 == 0) W_j.setZero();
      Matrix6 L_new;
      Matrix12 Q;
      columnTransform(L_jj, W_j, L_new, Q);
      EXPECT_LE((Q.transpose() * Q - Matrix12::Identity()).cwiseAbs().maxCoeff(), 1e-14);
      Eigen::Matrix<double, 6, 12> Z;
      Z << L_jj, W_j;
      const Eigen::Matrix<double, 6, 12> ZQ = Z * Q;
      EXPECT_LE(ZQ.rightCols<6>().cwiseAbs().maxCoeff(), 1e-14 * 6 * scale) << scale;
      EXPECT_LE((ZQ.leftCols<6>() - L_new).cwiseAbs().maxCoeff(), 1e-14 * 6 * scale) << scale;
      EXPECT_EQ(Matrix6(L_new.triangularView<Eigen::StrictlyUpper>()), Matrix6::Zero());
      EXPECT_GT(L_new.diagonal().minCoeff(), 0.0);
      const Matrix6 expected = L_jj * L_jj.transpose() + W_j * W_j.transpose();
      EXPECT_LE((L_new * L_new.transpose() - expected).cwiseAbs().maxCoeff(),
                1e-13 * expected.cwiseAbs().maxCoeff());
    }
  }
}

TEST(BlockKernels, DispatcherComputesTheProduct) {
  std::mt19937 rng(5);
  const Matrix6 A = randomBlock(rng, 2.0), B = randomBlock(rng, 2.0), C0 = randomBlock(rng, 4.0);
  Matrix6 C = C0;
  subtractProductTransposed(A, B, C);
  const Matrix6 expected = C0 - A * B.transpose();
  EXPECT_LE((C - expected).cwiseAbs().maxCoeff(), 1e-13);

  Matrix12 Q = Matrix12::Identity();
  Q.row(0).swap(Q.row(11));  // a permutation: exchanges column 0 of A and column 5 of B
  Matrix6 A_out, B_out;
  rotatePair(&A, &B, Q, A_out, B_out);
  EXPECT_EQ(A_out.col(0), B.col(5));
  EXPECT_EQ(B_out.col(5), A.col(0));
  EXPECT_EQ(A_out.col(3), A.col(3));

  Vector6 r = Vector6::Ones();
  const Vector6 x = B.col(2);
  const int row = 0;
  subtractTransposedGather(&A, &row, 1, &x, r);
  EXPECT_LE((r - (Vector6::Ones() - A.transpose() * x)).cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
}  // namespace lcl::backend::kernels
