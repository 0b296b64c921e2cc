#pragma once
// Private: the block-sparse Gauss-Newton normal equations H dx = -g of a factor graph,
// H = sum_f J_f^T J_f and g = sum_f J_f^T r_f, assembled straight into the upper triangle of a
// CHOLMOD CSC matrix. Variables are ordered by key; the scalar pattern and, for every pair of
// variables a factor couples, the offset of their block in each CSC column are computed once
// in the constructor. linearize() then only overwrites numbers: one LinearizedFactor buffer per
// factor is reused, so an iteration allocates nothing.

#include <unordered_map>
#include <vector>

#include "cholmod_handles.hpp"
#include "lcl/backend/factor_graph.hpp"

namespace lcl::backend::internal {

/// One variable of the system: its key, tangent dimension and first scalar column.
struct VariableSlot {
  Key key;
  int dim = 0;
  int offset = 0;
};

class NormalEquations {
 public:
  /// Orders the variables of `values`, checks that the graph and values match, builds the
  /// pattern. Throws KeyNotFound (a factor key not in `values`) or IndeterminantSystem (a
  /// variable no factor touches), naming the key.
  NormalEquations(const FactorGraph& graph, const Values& values, CholmodCommon& common);

  /// Relinearizes every factor at `values` and assembles H and g. Throws NumericalError
  /// naming the factor's keys if a residual or Jacobian is not finite.
  void linearize(const Values& values);

  /// Sets diag(H) to its undamped value plus `lambda` times: diag(H) clamped to [1e-6, 1e32]
  /// (`diagonal`) or 1.
  void damp(double lambda, bool diagonal);

  /// H (upper triangle, stype 1) for CHOLMOD; its pattern never changes.
  cholmod_sparse* hessian() { return H_.get(); }
  /// g = J^T r (length dim()).
  const VectorX& gradient() const { return g_; }
  /// Predicted decrease of the linearized objective for a step dx: -g.dx - 0.5 dx.H.dx,
  /// with the undamped H.
  double modelDecrease(const VectorX& dx) const;

  int dim() const { return dim_; }
  const std::vector<VariableSlot>& variables() const { return variables_; }
  /// The variable that owns scalar column `column`.
  const VariableSlot& variableOfColumn(int column) const;
  /// Index into variables() of `key`; throws KeyNotFound.
  int indexOf(Key key) const;

  /// `out[k] = values[k] ⊕ dx[k]` for every variable; `out` must hold the same keys.
  void retract(const Values& values, const VectorX& dx, Values& out) const;

 private:
  void buildPattern();
  void assembleFactor(std::size_t f);

  const FactorGraph& graph_;
  CholmodCommon& common_;
  std::vector<VariableSlot> variables_;
  std::unordered_map<Key, int> index_of_key_;
  int dim_ = 0;
  // Per factor: its variables' indices, and for each key pair (k <= l in key order) the row
  // offset of the block inside its CSC columns; both flattened with begin indices.
  std::vector<int> factor_vars_;
  std::vector<int> factor_vars_begin_;
  std::vector<int> shape_dims_;  // workspace of linearize(): tangent dims of one factor's keys
  std::vector<int> pair_row_offset_;
  std::vector<int> pair_begin_;
  std::vector<LinearizedFactor> linearized_;
  CholmodSparse H_;
  std::vector<double> undamped_diagonal_;
  VectorX g_;
};

}  // namespace lcl::backend::internal
