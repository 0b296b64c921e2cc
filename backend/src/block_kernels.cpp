#include "block_kernels.hpp"

#include "lcl/core/exceptions.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LCL_BLOCK_KERNELS_AVX2 1
#include <immintrin.h>
#endif

namespace lcl::backend::kernels {

// Householder QR of Z = [L_jj^T; W_j^T]: the top of Z is upper triangular and stays so, so the
// reflector of column k has its nonzeros in rows k and 6..11 only (LAPACK's dlarfg convention,
// its first entry 1).
void columnTransform(const Matrix6& L_jj, const Matrix6& W_j, Matrix6& L_new, Matrix12& Q) {
  Matrix6 R = L_jj.transpose();  // rows 0..5 of Z
  Matrix6 B = W_j.transpose();   // rows 6..11 of Z
  Matrix6 V;                     // column k: rows 6..11 of reflector k
  Vector6 tau;
  for (int k = 0; k < 6; ++k) {
    const double alpha = R(k, k);
    const double sigma = B.col(k).squaredNorm();
    if (sigma == 0) {
      tau[k] = 0;
      V.col(k).setZero();
      continue;
    }
    const double norm = std::sqrt(alpha * alpha + sigma);
    const double beta = alpha > 0 ? -norm : norm;
    tau[k] = (beta - alpha) / beta;
    V.col(k) = B.col(k) / (alpha - beta);
    R(k, k) = beta;
    B.col(k).setZero();
    for (int c = k + 1; c < 6; ++c) {
      const double w = tau[k] * (R(k, c) + V.col(k).dot(B.col(c)));
      R(k, c) -= w;
      B.col(c) -= w * V.col(k);
    }
  }
  // Q = P_0 P_1 ... P_5, each P_k = I - tau_k v_k v_k^T applied from the right.
  Q.setIdentity();
  for (int k = 0; k < 6; ++k) {
    if (tau[k] == 0) continue;
    const Eigen::Matrix<double, 12, 1> w = tau[k] * (Q.col(k) + Q.rightCols<6>() * V.col(k));
    Q.col(k) -= w;
    Q.rightCols<6>().noalias() -= w * V.col(k).transpose();
  }
  L_new = R.transpose();
  for (int e = 0; e < 6; ++e) {
    if (L_new(e, e) < 0) {
      L_new.col(e) = -L_new.col(e);
      Q.col(e) = -Q.col(e);
    }
  }
}

void rotatePairGeneric(const Matrix6* A, const Matrix6* B, const Matrix12& Q, Matrix6& A_out,
                       Matrix6& B_out) {
  Eigen::Matrix<double, 6, 12> X = Eigen::Matrix<double, 6, 12>::Zero();
  if (A) X.noalias() += *A * Q.topRows<6>();
  if (B) X.noalias() += *B * Q.bottomRows<6>();
  A_out = X.leftCols<6>();
  B_out = X.rightCols<6>();
}

void subtractTransposedGatherGeneric(const Matrix6* blocks, const int* rows, std::size_t count,
                                     const Vector6* x, Vector6& r) {
  for (std::size_t q = 0; q < count; ++q) r.noalias() -= blocks[q].transpose() * x[rows[q]];
}

#ifdef LCL_BLOCK_KERNELS_AVX2

bool hasAvx2Fma() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }

namespace {

// Column c of C loses (kSubtract) or is the sum over k of column k of A times B(c, k): A stays
// in registers (rows 0-3 of each column in a 256-bit register, rows 4-5 in a 128-bit one, 12 of
// the 16), C streams through once. Raw pointers only: no Eigen code is compiled for AVX2.
template <bool kSubtract>
__attribute__((target("avx2,fma"))) void productAvx2(const double* A, const double* B, double* C) {
  __m256d a_top[6];
  __m128d a_bottom[6];
  for (int k = 0; k < 6; ++k) {
    a_top[k] = _mm256_loadu_pd(A + 6 * k);
    a_bottom[k] = _mm_loadu_pd(A + 6 * k + 4);
  }
  for (int c = 0; c < 6; ++c) {
    __m256d top = kSubtract ? _mm256_loadu_pd(C + 6 * c) : _mm256_setzero_pd();
    __m128d bottom = kSubtract ? _mm_loadu_pd(C + 6 * c + 4) : _mm_setzero_pd();
    for (int k = 0; k < 6; ++k) {
      const __m256d b = _mm256_broadcast_sd(B + c + 6 * k);
      if (kSubtract) {
        top = _mm256_fnmadd_pd(a_top[k], b, top);
        bottom = _mm_fnmadd_pd(a_bottom[k], _mm256_castpd256_pd128(b), bottom);
      } else {
        top = _mm256_fmadd_pd(a_top[k], b, top);
        bottom = _mm_fmadd_pd(a_bottom[k], _mm256_castpd256_pd128(b), bottom);
      }
    }
    _mm256_storeu_pd(C + 6 * c, top);
    _mm_storeu_pd(C + 6 * c + 4, bottom);
  }
}

// Adds (kAccumulate) or writes M Q(rows, c) for every output column c, with M's six columns held
// in registers as in productAvx2 and one broadcast per entry of Q.
template <bool kAccumulate>
__attribute__((target("avx2,fma"))) void rotateHalf(const double* M, const double* Q_rows,
                                                    double* const* out) {
  __m256d m_top[6];
  __m128d m_bottom[6];
  for (int k = 0; k < 6; ++k) {
    m_top[k] = _mm256_loadu_pd(M + 6 * k);
    m_bottom[k] = _mm_loadu_pd(M + 6 * k + 4);
  }
  for (int c = 0; c < 12; ++c) {
    __m256d top = kAccumulate ? _mm256_loadu_pd(out[c]) : _mm256_setzero_pd();
    __m128d bottom = kAccumulate ? _mm_loadu_pd(out[c] + 4) : _mm_setzero_pd();
    const double* q = Q_rows + 12 * c;
    for (int k = 0; k < 6; ++k) {
      const __m256d b = _mm256_broadcast_sd(q + k);
      top = _mm256_fmadd_pd(m_top[k], b, top);
      bottom = _mm_fmadd_pd(m_bottom[k], _mm256_castpd256_pd128(b), bottom);
    }
    _mm256_storeu_pd(out[c], top);
    _mm_storeu_pd(out[c] + 4, bottom);
  }
}

// [A_out B_out] = A Q(0..5, :) + B Q(6..11, :), A's and then B's columns in registers.
template <bool kHasA, bool kHasB>
void rotateAvx2(const double* A, const double* B, const double* Q, double* A_out, double* B_out) {
  double* out[12];
  for (int c = 0; c < 6; ++c) {
    out[c] = A_out + 6 * c;
    out[6 + c] = B_out + 6 * c;
  }
  if (kHasA) rotateHalf<false>(A, Q, out);
  if (kHasB) rotateHalf<kHasA>(B, Q + 6, out);
}

// r_c -= sum_q dot(column c of block q, x_q): elementwise products summed per column, one
// horizontal sum per column at the end.
__attribute__((target("avx2,fma"))) void gatherAvx2(const Matrix6* blocks, const int* rows,
                                                    std::size_t count, const Vector6* x,
                                                    double* r) {
  __m256d top[6];
  __m128d bottom[6];
  for (int c = 0; c < 6; ++c) {
    top[c] = _mm256_setzero_pd();
    bottom[c] = _mm_setzero_pd();
  }
  for (std::size_t q = 0; q < count; ++q) {
    const double* L = blocks[q].data();
    const double* xq = x[rows[q]].data();
    const __m256d x_top = _mm256_loadu_pd(xq);
    const __m128d x_bottom = _mm_loadu_pd(xq + 4);
    for (int c = 0; c < 6; ++c) {
      top[c] = _mm256_fmadd_pd(_mm256_loadu_pd(L + 6 * c), x_top, top[c]);
      bottom[c] = _mm_fmadd_pd(_mm_loadu_pd(L + 6 * c + 4), x_bottom, bottom[c]);
    }
  }
  for (int c = 0; c < 6; ++c) {
    const __m128d half = _mm_add_pd(
        _mm_add_pd(_mm256_castpd256_pd128(top[c]), _mm256_extractf128_pd(top[c], 1)), bottom[c]);
    r[c] -= _mm_cvtsd_f64(_mm_add_sd(half, _mm_unpackhi_pd(half, half)));
  }
}

}  // namespace

void rotatePairAvx2(const Matrix6* A, const Matrix6* B, const Matrix12& Q, Matrix6& A_out,
                    Matrix6& B_out) {
  if (A && B) {
    rotateAvx2<true, true>(A->data(), B->data(), Q.data(), A_out.data(), B_out.data());
  } else if (A) {
    rotateAvx2<true, false>(A->data(), nullptr, Q.data(), A_out.data(), B_out.data());
  } else if (B) {
    rotateAvx2<false, true>(nullptr, B->data(), Q.data(), A_out.data(), B_out.data());
  } else {
    A_out.setZero();
    B_out.setZero();
  }
}

void subtractTransposedGatherAvx2(const Matrix6* blocks, const int* rows, std::size_t count,
                                  const Vector6* x, Vector6& r) {
  gatherAvx2(blocks, rows, count, x, r.data());
}

void subtractProductTransposedAvx2(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  productAvx2<true>(A.data(), B.data(), C.data());
}

void productTransposedAvx2(const Matrix6& A, const Matrix6& B, Matrix6& C) {
  productAvx2<false>(A.data(), B.data(), C.data());
}

#else

bool hasAvx2Fma() { return false; }

void subtractProductTransposedAvx2(const Matrix6& /*A*/, const Matrix6& /*B*/, Matrix6& /*C*/) {
  throw Error("subtractProductTransposedAvx2: not built for this processor");
}

void productTransposedAvx2(const Matrix6& /*A*/, const Matrix6& /*B*/, Matrix6& /*C*/) {
  throw Error("productTransposedAvx2: not built for this processor");
}

void rotatePairAvx2(const Matrix6* /*A*/, const Matrix6* /*B*/, const Matrix12& /*Q*/,
                    Matrix6& /*A_out*/, Matrix6& /*B_out*/) {
  throw Error("rotatePairAvx2: not built for this processor");
}

void subtractTransposedGatherAvx2(const Matrix6* /*blocks*/, const int* /*rows*/,
                                  std::size_t /*count*/, const Vector6* /*x*/, Vector6& /*r*/) {
  throw Error("subtractTransposedGatherAvx2: not built for this processor");
}

#endif

}  // namespace lcl::backend::kernels
