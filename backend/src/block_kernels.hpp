#pragma once
// The smoother's inner loops on 6x6 blocks (column-major Matrix6): the product C -= A B^T of
// the left-looking column recomputation, the transform [A B] Q of the rank update and the
// gather r -= sum L_q^T x_q of back-substitution, each with a 256-bit FMA version chosen at
// run time on x86-64 processors that have AVX2 and FMA (the library itself is built for
// baseline x86-64); and the scalar 6x6 Cholesky and triangular inverse.

#include <cmath>

#include "lcl/core/conventions.hpp"

namespace lcl::backend::kernels {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

/// True when subtractProductTransposed uses the AVX2 + FMA version.
bool hasAvx2Fma();

/// C -= A B^T with Eigen (any processor).
inline void subtractProductTransposedGeneric(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  C.noalias() -= A * B.transpose();
}

/// C -= A B^T with AVX2 + FMA. Only call when hasAvx2Fma().
void subtractProductTransposedAvx2(const Matrix6& A, const Matrix6& B, Matrix6& C);

/// C -= A B^T, the fastest version this processor runs.
inline void subtractProductTransposed(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  static const bool avx2 = hasAvx2Fma();
  if (avx2) {
    subtractProductTransposedAvx2(A, B, C);
  } else {
    subtractProductTransposedGeneric(A, B, C);
  }
}

/// C = A B^T with AVX2 + FMA. Only call when hasAvx2Fma().
void productTransposedAvx2(const Matrix6& A, const Matrix6& B, Matrix6& C);

/// C = A B^T, the fastest version this processor runs.
inline void productTransposed(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  static const bool avx2 = hasAvx2Fma();
  if (avx2) {
    productTransposedAvx2(A, B, C);
  } else {
    C.noalias() = A * B.transpose();
  }
}

/// [A_out B_out] = [A B] Q (6x12 times 12x12); a null A or B stands for a zero block.
void rotatePairGeneric(const Matrix6* A, const Matrix6* B, const Matrix12& Q, Matrix6& A_out,
                       Matrix6& B_out);
/// rotatePairGeneric with AVX2 + FMA. Only call when hasAvx2Fma().
void rotatePairAvx2(const Matrix6* A, const Matrix6* B, const Matrix12& Q, Matrix6& A_out,
                    Matrix6& B_out);
/// [A_out B_out] = [A B] Q, the fastest version this processor runs.
inline void rotatePair(const Matrix6* A, const Matrix6* B, const Matrix12& Q, Matrix6& A_out,
                       Matrix6& B_out) {
  static const bool avx2 = hasAvx2Fma();
  if (avx2) {
    rotatePairAvx2(A, B, Q, A_out, B_out);
  } else {
    rotatePairGeneric(A, B, Q, A_out, B_out);
  }
}

/// Orthogonal Q with [L_jj W_j] Q = [L_new 0] (6x12 times 12x12), L_new lower triangular with a
/// positive diagonal, so L_new L_new^T = L_jj L_jj^T + W_j W_j^T: the rank update's transform of
/// one column, for L_jj lower triangular.
void columnTransform(const Matrix6& L_jj, const Matrix6& W_j, Matrix6& L_new, Matrix12& Q);

/// r -= sum over q < count of blocks[q]^T x[rows[q]].
void subtractTransposedGatherGeneric(const Matrix6* blocks, const int* rows, std::size_t count,
                                     const Vector6* x, Vector6& r);
/// subtractTransposedGatherGeneric with AVX2 + FMA. Only call when hasAvx2Fma().
void subtractTransposedGatherAvx2(const Matrix6* blocks, const int* rows, std::size_t count,
                                  const Vector6* x, Vector6& r);
/// r -= sum over q < count of blocks[q]^T x[rows[q]], the fastest version this processor runs.
inline void subtractTransposedGather(const Matrix6* blocks, const int* rows, std::size_t count,
                                     const Vector6* x, Vector6& r) {
  static const bool avx2 = hasAvx2Fma();
  if (avx2) {
    subtractTransposedGatherAvx2(blocks, rows, count, x, r);
  } else {
    subtractTransposedGatherGeneric(blocks, rows, count, x, r);
  }
}

/// L with L L^T = D (lower triangular, upper part zero); false if a pivot is not positive.
/// Scalar loops: Eigen's LLT works on runtime-sized sub-blocks even for a fixed 6x6.
inline bool choleskyLower(const Matrix6& D, Matrix6& L) {
  L.setZero();
  for (int j = 0; j < 6; ++j) {
    double pivot = D(j, j);
    for (int k = 0; k < j; ++k) pivot -= L(j, k) * L(j, k);
    if (!(pivot > 0.0)) return false;
    L(j, j) = std::sqrt(pivot);
    const double inverse = 1.0 / L(j, j);
    for (int i = j + 1; i < 6; ++i) {
      double sum = D(i, j);
      for (int k = 0; k < j; ++k) sum -= L(i, k) * L(j, k);
      L(i, j) = sum * inverse;
    }
  }
  return true;
}

/// Inverse of a lower-triangular 6x6 block by forward substitution (Eigen's triangular solve
/// with a matrix right-hand side takes its general blocked path even at fixed size).
inline Matrix6 lowerTriangularInverse(const Matrix6& L) {
  Matrix6 X = Matrix6::Zero();
  for (int j = 0; j < 6; ++j) {
    X(j, j) = 1.0 / L(j, j);
    for (int i = j + 1; i < 6; ++i) {
      double sum = 0.0;
      for (int k = j; k < i; ++k) sum += L(i, k) * X(k, j);
      X(i, j) = -sum / L(i, i);
    }
  }
  return X;
}

}  // namespace lcl::backend::kernels
