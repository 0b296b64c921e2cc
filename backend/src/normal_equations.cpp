#include "normal_equations.hpp"

#include <algorithm>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::backend::internal {
namespace {

std::string keyList(const KeyVector& keys) {
  std::string names;
  for (Key key : keys) names += (names.empty() ? "" : " ") + key.toString();
  return names;
}

bool isFinite(const LinearizedFactor& lin) {
  if (!lin.residual.allFinite()) return false;
  for (const MatrixX& J : lin.jacobians) {
    if (!J.allFinite()) return false;
  }
  return true;
}

/// Adds the `rows x cols` block B into the CSC columns `col_start..` at `row_offset` within each
/// column. A diagonal block contributes its upper triangle only.
template <class Block>
void addBlock(const Block& B, const int* colptr, int col_start, int row_offset, bool diagonal,
              double* x) {
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    double* column = x + colptr[col_start + c] + row_offset;
    const Eigen::Index rows = diagonal ? c + 1 : B.rows();
    for (Eigen::Index r = 0; r < rows; ++r) column[r] += B(r, c);
  }
}

}  // namespace

NormalEquations::NormalEquations(const FactorGraph& graph, const Values& values,
                                 CholmodCommon& common)
    : graph_(graph), common_(common), linearized_(graph.size()) {
  for (Key key : values.keys()) {
    const int dim = tangentDim(values.valueAt(key));
    index_of_key_.emplace(key, static_cast<int>(variables_.size()));
    variables_.push_back({key, dim, dim_});
    dim_ += dim;
  }
  std::vector<bool> touched(variables_.size(), false);
  factor_vars_begin_.reserve(graph.size() + 1);
  for (std::size_t f = 0; f < graph.size(); ++f) {
    factor_vars_begin_.push_back(static_cast<int>(factor_vars_.size()));
    const KeyVector& keys = graph[f]->keys();
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const auto it = index_of_key_.find(keys[k]);
      if (it == index_of_key_.end()) {
        throw KeyNotFound("factor " + std::to_string(f) + " on " + keyList(keys) + ": variable " +
                          keys[k].toString() + " is not in the initial values");
      }
      if (std::find(keys.begin(), keys.begin() + k, keys[k]) != keys.begin() + k) {
        throw InvalidArgument("factor " + std::to_string(f) + " lists variable " +
                              keys[k].toString() + " twice");
      }
      factor_vars_.push_back(it->second);
      touched[it->second] = true;
    }
  }
  factor_vars_begin_.push_back(static_cast<int>(factor_vars_.size()));
  for (std::size_t v = 0; v < variables_.size(); ++v) {
    if (!touched[v]) {
      throw IndeterminantSystem("variable " + variables_[v].key.toString() +
                                " is in the initial values but no factor constrains it");
    }
  }
  buildPattern();
  g_.setZero(dim_);
}

void NormalEquations::buildPattern() {
  const int num_vars = static_cast<int>(variables_.size());
  // Block rows a <= b of every block column b (the diagonal always), sorted and unique.
  std::vector<std::vector<int>> block_rows(num_vars);
  for (int v = 0; v < num_vars; ++v) block_rows[v].push_back(v);
  for (std::size_t f = 0; f + 1 < factor_vars_begin_.size(); ++f) {
    for (int k = factor_vars_begin_[f]; k < factor_vars_begin_[f + 1]; ++k) {
      for (int l = k + 1; l < factor_vars_begin_[f + 1]; ++l) {
        const int a = std::min(factor_vars_[k], factor_vars_[l]);
        const int b = std::max(factor_vars_[k], factor_vars_[l]);
        block_rows[b].push_back(a);
      }
    }
  }
  std::vector<std::vector<int>> row_offsets(num_vars);
  std::size_t nnz = 0;
  for (int b = 0; b < num_vars; ++b) {
    std::vector<int>& rows = block_rows[b];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    int offset = 0;
    for (int a : rows) {
      row_offsets[b].push_back(offset);
      offset += variables_[a].dim;
    }
    const int dim_b = variables_[b].dim;
    const int above = offset - dim_b;
    nnz += static_cast<std::size_t>(above * dim_b + dim_b * (dim_b + 1) / 2);
  }

  cholmod_common* c = common_.get();
  H_ = CholmodSparse(cholmod_allocate_sparse(dim_, dim_, nnz, 1, 1, 1, CHOLMOD_REAL, c),
                     CholmodDeleter<cholmod_sparse>{c});
  if (!H_) throw NumericalError("CHOLMOD could not allocate the normal equations");
  int* colptr = static_cast<int*>(H_->p);
  int* rowidx = static_cast<int*>(H_->i);
  int pos = 0;
  for (int b = 0; b < num_vars; ++b) {
    const VariableSlot& col_var = variables_[b];
    for (int lc = 0; lc < col_var.dim; ++lc) {
      colptr[col_var.offset + lc] = pos;
      for (int a : block_rows[b]) {
        const int rows = a == b ? lc + 1 : variables_[a].dim;
        for (int r = 0; r < rows; ++r) rowidx[pos++] = variables_[a].offset + r;
      }
    }
  }
  colptr[dim_] = pos;

  // Row offset of each key pair's block in its column.
  pair_begin_.reserve(graph_.size() + 1);
  for (std::size_t f = 0; f + 1 < factor_vars_begin_.size(); ++f) {
    pair_begin_.push_back(static_cast<int>(pair_row_offset_.size()));
    for (int k = factor_vars_begin_[f]; k < factor_vars_begin_[f + 1]; ++k) {
      for (int l = k; l < factor_vars_begin_[f + 1]; ++l) {
        const int a = std::min(factor_vars_[k], factor_vars_[l]);
        const int b = std::max(factor_vars_[k], factor_vars_[l]);
        const auto it = std::lower_bound(block_rows[b].begin(), block_rows[b].end(), a);
        pair_row_offset_.push_back(row_offsets[b][it - block_rows[b].begin()]);
      }
    }
  }
  pair_begin_.push_back(static_cast<int>(pair_row_offset_.size()));
  undamped_diagonal_.assign(dim_, 0.0);
}

void NormalEquations::linearize(const Values& values) {
  double* x = static_cast<double*>(H_->x);
  std::fill(x, x + static_cast<int*>(H_->p)[dim_], 0.0);
  g_.setZero();
  for (std::size_t f = 0; f < graph_.size(); ++f) {
    graph_[f]->linearize(values, linearized_[f]);
    shape_dims_.clear();
    for (int a = factor_vars_begin_[f]; a < factor_vars_begin_[f + 1]; ++a) {
      shape_dims_.push_back(variables_[static_cast<std::size_t>(factor_vars_[a])].dim);
    }
    checkLinearizationShape(*graph_[f], shape_dims_, linearized_[f]);
    if (!isFinite(linearized_[f])) {
      throw NumericalError("factor " + std::to_string(f) + " on " + keyList(graph_[f]->keys()) +
                           ": residual or Jacobian is not finite");
    }
    assembleFactor(f);
  }
  const int* colptr = static_cast<int*>(H_->p);
  for (int c = 0; c < dim_; ++c) undamped_diagonal_[c] = x[colptr[c + 1] - 1];
}

void NormalEquations::assembleFactor(std::size_t f) {
  const LinearizedFactor& lin = linearized_[f];
  const int* vars = factor_vars_.data() + factor_vars_begin_[f];
  const int num_keys = factor_vars_begin_[f + 1] - factor_vars_begin_[f];
  const int* colptr = static_cast<int*>(H_->p);
  double* x = static_cast<double*>(H_->x);
  const bool all6 =
      lin.residual.size() == 6 && std::all_of(lin.jacobians.begin(), lin.jacobians.end(),
                                              [](const MatrixX& J) { return J.cols() == 6; });
  int pair = pair_begin_[f];
  for (int k = 0; k < num_keys; ++k) {
    const VariableSlot& vk = variables_[vars[k]];
    g_.segment(vk.offset, vk.dim).noalias() += lin.jacobians[k].transpose() * lin.residual;
    for (int l = k; l < num_keys; ++l, ++pair) {
      const bool k_first = vars[k] <= vars[l];
      const MatrixX& J_row = lin.jacobians[k_first ? k : l];
      const MatrixX& J_col = lin.jacobians[k_first ? l : k];
      const int col_start = variables_[vars[k_first ? l : k]].offset;
      const bool diagonal = k == l;
      if (all6) {
        using Map6 = Eigen::Map<const Matrix6>;
        Matrix6 B;
        B.noalias() = Map6(J_row.data()).transpose() * Map6(J_col.data());
        addBlock(B, colptr, col_start, pair_row_offset_[pair], diagonal, x);
      } else {
        const MatrixX B = J_row.transpose() * J_col;
        addBlock(B, colptr, col_start, pair_row_offset_[pair], diagonal, x);
      }
    }
  }
}

void NormalEquations::damp(double lambda, bool diagonal) {
  double* x = static_cast<double*>(H_->x);
  const int* colptr = static_cast<int*>(H_->p);
  for (int c = 0; c < dim_; ++c) {
    const double d = undamped_diagonal_[c];
    const double scale = diagonal ? std::clamp(d, 1e-6, 1e32) : 1.0;
    x[colptr[c + 1] - 1] = d + lambda * scale;
  }
}

double NormalEquations::modelDecrease(const VectorX& dx) const {
  const double* x = static_cast<const double*>(H_->x);
  const int* colptr = static_cast<const int*>(H_->p);
  const int* rowidx = static_cast<const int*>(H_->i);
  double quadratic = 0.0;
  for (int c = 0; c < dim_; ++c) {
    const int last = colptr[c + 1] - 1;
    double column_sum = 0.0;
    for (int p = colptr[c]; p < last; ++p) column_sum += x[p] * dx[rowidx[p]];
    quadratic += dx[c] * (2.0 * column_sum + undamped_diagonal_[c] * dx[c]);
  }
  return -g_.dot(dx) - 0.5 * quadratic;
}

const VariableSlot& NormalEquations::variableOfColumn(int column) const {
  const auto it =
      std::upper_bound(variables_.begin(), variables_.end(), column,
                       [](int col, const VariableSlot& slot) { return col < slot.offset; });
  return *(it - 1);
}

int NormalEquations::indexOf(Key key) const {
  const auto it = index_of_key_.find(key);
  if (it == index_of_key_.end()) {
    throw KeyNotFound("variable " + key.toString() + " is not in the graph's values");
  }
  return it->second;
}

void NormalEquations::retract(const Values& values, const VectorX& dx, Values& out) const {
  for (const VariableSlot& slot : variables_) {
    out.update(slot.key, lcl::retract(values.valueAt(slot.key), dx.segment(slot.offset, slot.dim)));
  }
}

}  // namespace lcl::backend::internal
