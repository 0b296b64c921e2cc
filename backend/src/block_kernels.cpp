#include "block_kernels.hpp"

#include "lcl/core/exceptions.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LCL_BLOCK_KERNELS_AVX2 1
#include <immintrin.h>
#endif

namespace lcl::backend::kernels {

#ifdef LCL_BLOCK_KERNELS_AVX2

bool hasAvx2Fma() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }

namespace {

// Column c of C loses the sum over k of column k of A times B(c, k): rows 0-3 in a 256-bit
// register, rows 4-5 in a 128-bit one. Raw pointers only: no Eigen code is compiled for AVX2.
__attribute__((target("avx2,fma"))) void subtractAvx2(const double* A, const double* B, double* C) {
  for (int c = 0; c < 6; ++c) {
    __m256d top = _mm256_loadu_pd(C + 6 * c);
    __m128d bottom = _mm_loadu_pd(C + 6 * c + 4);
    for (int k = 0; k < 6; ++k) {
      const double b = B[c + 6 * k];
      top = _mm256_fnmadd_pd(_mm256_loadu_pd(A + 6 * k), _mm256_set1_pd(b), top);
      bottom = _mm_fnmadd_pd(_mm_loadu_pd(A + 6 * k + 4), _mm_set1_pd(b), bottom);
    }
    _mm256_storeu_pd(C + 6 * c, top);
    _mm_storeu_pd(C + 6 * c + 4, bottom);
  }
}

}  // namespace

void subtractProductTransposedAvx2(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  subtractAvx2(A.data(), B.data(), C.data());
}

#else

bool hasAvx2Fma() { return false; }

void subtractProductTransposedAvx2(const Matrix6& /*A*/, const Matrix6& /*B*/, Matrix6& /*C*/) {
  throw Error("subtractProductTransposedAvx2: not built for this processor");
}

#endif

}  // namespace lcl::backend::kernels
