#include "lcl/backend/marginals.hpp"

#include "normal_equations.hpp"
#include "solver_support.hpp"
#include "sparse_cholesky.hpp"

namespace lcl::backend {

struct Marginals::Impl {
  Impl(const FactorGraph& g, const Values& values)
      : graph(g), system(graph, values, common), cholesky(common) {}

  FactorGraph graph;  // a copy of the (shared) factor list, so the system never dangles
  internal::CholmodCommon common;
  internal::NormalEquations system;
  internal::SparseCholesky cholesky;
};

Marginals::Marginals(const FactorGraph& graph, const Values& values)
    : impl_(std::make_unique<Impl>(graph, values)) {
  internal::NormalEquations& system = impl_->system;
  system.linearize(values);
  impl_->cholesky.analyze(system.hessian());
  const int failed_column = impl_->cholesky.factorize(system.hessian());
  if (failed_column >= 0) internal::throwIndeterminant(system, failed_column);
}

Marginals::~Marginals() = default;
Marginals::Marginals(Marginals&&) noexcept = default;
Marginals& Marginals::operator=(Marginals&&) noexcept = default;

MatrixX Marginals::marginalCovariance(Key key) const { return jointCovariance({key}); }

MatrixX Marginals::jointCovariance(const KeyVector& keys) const {
  const internal::NormalEquations& system = impl_->system;
  std::vector<internal::VariableSlot> slots;
  int total = 0;
  for (Key key : keys) {
    slots.push_back(system.variables()[system.indexOf(key)]);
    total += slots.back().dim;
  }
  // Columns of H^-1 for the requested variables: solve H X = E with unit columns E.
  MatrixX E = MatrixX::Zero(system.dim(), total);
  int col = 0;
  for (const internal::VariableSlot& slot : slots) {
    for (int d = 0; d < slot.dim; ++d) E(slot.offset + d, col++) = 1.0;
  }
  const MatrixX X = impl_->cholesky.solve(E);
  MatrixX covariance(total, total);
  int row = 0;
  for (const internal::VariableSlot& slot : slots) {
    covariance.middleRows(row, slot.dim) = X.middleRows(slot.offset, slot.dim);
    row += slot.dim;
  }
  // Symmetrize away roundoff.
  return 0.5 * (covariance + covariance.transpose());
}

}  // namespace lcl::backend
