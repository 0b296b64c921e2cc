#include "sparse_cholesky.hpp"

#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "serial_openmp.hpp"

namespace lcl::backend::internal {
namespace {

/// Diagonal entry of column j of an upper-triangular CSC matrix with sorted rows.
double diagonalOf(const cholmod_sparse* A, int j) {
  const int* colptr = static_cast<const int*>(A->p);
  return static_cast<const double*>(A->x)[colptr[j + 1] - 1];
}

}  // namespace

void SparseCholesky::analyze(cholmod_sparse* A) {
  cholmod_common* c = common_.get();
  const SerialOpenMpScope serial;
  L_ = CholmodFactor(cholmod_analyze(A, c), CholmodDeleter<cholmod_factor>{c});
  if (!L_) {
    throw NumericalError("CHOLMOD analysis failed (status " + std::to_string(c->status) + ")");
  }
  const auto n = static_cast<std::size_t>(A->nrow);
  b_ = CholmodDense(cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, c),
                    CholmodDeleter<cholmod_dense>{c});
  x_ = CholmodDense(nullptr, CholmodDeleter<cholmod_dense>{c});
  y_ = CholmodDense(nullptr, CholmodDeleter<cholmod_dense>{c});
  e_ = CholmodDense(nullptr, CholmodDeleter<cholmod_dense>{c});
}

int SparseCholesky::factorize(cholmod_sparse* A) {
  cholmod_common* c = common_.get();
  {
    const SerialOpenMpScope serial;
    cholmod_factorize(A, L_.get(), c);
  }
  const int* perm = static_cast<const int*>(L_->Perm);
  if (c->status == CHOLMOD_NOT_POSDEF) return perm[L_->minor];
  if (c->status < CHOLMOD_OK) {
    throw NumericalError("CHOLMOD factorization failed (status " + std::to_string(c->status) + ")");
  }
  return firstTinyPivot(A);
}

int SparseCholesky::firstTinyPivot(const cholmod_sparse* A) const {
  const int* perm = static_cast<const int*>(L_->Perm);
  const double* Lx = static_cast<const double*>(L_->x);
  auto tiny = [&](int k, double pivot) {
    const double a = diagonalOf(A, perm[k]);
    return !(pivot > kRelativePivotTol * a) || !std::isfinite(pivot);
  };
  if (L_->is_super) {
    const int* super = static_cast<const int*>(L_->super);
    const int* pi = static_cast<const int*>(L_->pi);
    const int* px = static_cast<const int*>(L_->px);
    for (std::size_t s = 0; s < L_->nsuper; ++s) {
      const int nrows = pi[s + 1] - pi[s];
      for (int k = super[s]; k < super[s + 1]; ++k) {
        const int local = k - super[s];
        const double l_kk = Lx[px[s] + local * nrows + local];
        if (tiny(k, l_kk * l_kk)) return perm[k];
      }
    }
    return -1;
  }
  const int* Lp = static_cast<const int*>(L_->p);
  for (std::size_t k = 0; k < L_->n; ++k) {
    const double d = Lx[Lp[k]];
    if (tiny(static_cast<int>(k), L_->is_ll ? d * d : d)) return perm[k];
  }
  return -1;
}

void SparseCholesky::solve(const VectorX& b, VectorX& x) {
  cholmod_common* c = common_.get();
  double* bx = static_cast<double*>(b_->x);
  std::copy(b.data(), b.data() + b.size(), bx);
  cholmod_dense* X = x_.release();
  cholmod_dense* Y = y_.release();
  cholmod_dense* E = e_.release();
  const int ok = cholmod_solve2(CHOLMOD_A, L_.get(), b_.get(), nullptr, &X, nullptr, &Y, &E, c);
  x_.reset(X);
  y_.reset(Y);
  e_.reset(E);
  if (!ok) throw NumericalError("CHOLMOD solve failed (status " + std::to_string(c->status) + ")");
  const double* xx = static_cast<const double*>(x_->x);
  x.resize(b.size());
  std::copy(xx, xx + b.size(), x.data());
}

MatrixX SparseCholesky::solve(const MatrixX& B) {
  cholmod_common* c = common_.get();
  CholmodDense Bd(cholmod_allocate_dense(B.rows(), B.cols(), B.rows(), CHOLMOD_REAL, c),
                  CholmodDeleter<cholmod_dense>{c});
  Eigen::Map<MatrixX>(static_cast<double*>(Bd->x), B.rows(), B.cols()) = B;
  CholmodDense X(cholmod_solve(CHOLMOD_A, L_.get(), Bd.get(), c), CholmodDeleter<cholmod_dense>{c});
  if (!X) throw NumericalError("CHOLMOD solve failed (status " + std::to_string(c->status) + ")");
  return Eigen::Map<const MatrixX>(static_cast<const double*>(X->x), B.rows(), B.cols());
}

}  // namespace lcl::backend::internal
