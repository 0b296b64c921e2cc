#pragma once
/// @file marginals.hpp
/// Marginal covariances of the Gaussian approximation of a graph at given values: blocks of
/// `(J^T J)^-1` from one sparse Cholesky factorization. Covariances of poses are in the tangent
/// of conventions.hpp ([omega; v], right perturbation), units rad^2, m^2.

#include <memory>

#include "lcl/backend/factor_graph.hpp"

namespace lcl::backend {

class Marginals {
 public:
  /// Linearizes and factorizes `graph` at `values`. Errors as in gauss_newton.hpp.
  Marginals(const FactorGraph& graph, const Values& values);
  ~Marginals();
  Marginals(Marginals&&) noexcept;
  Marginals& operator=(Marginals&&) noexcept;

  /// Marginal covariance of `key` (tangentDim x tangentDim). Throws KeyNotFound.
  MatrixX marginalCovariance(Key key) const;
  /// Joint covariance of `keys`, blocks in the given order. Throws KeyNotFound.
  MatrixX jointCovariance(const KeyVector& keys) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcl::backend
