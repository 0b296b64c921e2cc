#pragma once
// Private: supernodal CHOLMOD Cholesky of a fixed-pattern symmetric matrix. analyze() computes
// the fill-reducing ordering and the symbolic factor once; factorize() and solve() then run
// every iteration on new numbers, reusing the factor and the solve workspace.

#include "cholmod_handles.hpp"
#include "lcl/core/conventions.hpp"

namespace lcl::backend::internal {

class SparseCholesky {
 public:
  /// A pivot `L_kk^2` below this fraction of `A_kk` counts as singular: exact arithmetic would
  /// give zero (a gauge freedom), roundoff leaves a tiny positive number.
  static constexpr double kRelativePivotTol = 1e-11;

  explicit SparseCholesky(CholmodCommon& common) : common_(common) {}

  /// Fill-reducing ordering and symbolic factorization of `A` (upper triangle stored).
  void analyze(cholmod_sparse* A);
  /// Numeric factorization of `A` (same pattern as analyzed). Returns -1 on success, otherwise
  /// the column of `A` (original order) at which the matrix proved not positive definite.
  int factorize(cholmod_sparse* A);
  /// `x = A^-1 b` with the last factorization.
  void solve(const VectorX& b, VectorX& x);
  /// `X = A^-1 B` for a dense `B`.
  MatrixX solve(const MatrixX& B);

 private:
  int firstTinyPivot(const cholmod_sparse* A) const;

  CholmodCommon& common_;
  CholmodFactor L_;
  CholmodDense b_, x_, y_, e_;
};

}  // namespace lcl::backend::internal
