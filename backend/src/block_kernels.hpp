#pragma once
// The 6x6 block product that dominates the smoother's left-looking column recomputation,
// C -= A B^T (column-major Matrix6), with a 256-bit FMA version chosen at run time on x86-64
// processors that have AVX2 and FMA (the library itself is built for baseline x86-64).

#include "lcl/core/conventions.hpp"

namespace lcl::backend::kernels {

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

}  // namespace lcl::backend::kernels
