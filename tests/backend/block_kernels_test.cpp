// The smoother's 6x6 block product: the AVX2 + FMA version against Eigen, at random and large
// entries; the dispatcher picks one of them.
#include <gtest/gtest.h>

#include <random>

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

TEST(BlockKernels, DispatcherComputesTheProduct) {
  std::mt19937 rng(5);
  const Matrix6 A = randomBlock(rng, 2.0), B = randomBlock(rng, 2.0), C0 = randomBlock(rng, 4.0);
  Matrix6 C = C0;
  subtractProductTransposed(A, B, C);
  const Matrix6 expected = C0 - A * B.transpose();
  EXPECT_LE((C - expected).cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
}  // namespace lcl::backend::kernels
