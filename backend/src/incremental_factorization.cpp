// Block Cholesky maintenance of IncrementalSmoother: accumulation of H, recomputation of the
// columns of L along elimination-tree paths (left-looking), forward and partial back
// substitution. Derivation in docs/math/incremental_smoother.md.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "block_kernels.hpp"
#include "incremental_state.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

bool allFinite(const LinearizedFactor& lin) {
  if (!lin.residual.allFinite()) return false;
  for (const MatrixX& J : lin.jacobians) {
    if (!J.allFinite()) return false;
  }
  return true;
}

/// Block (i, j) of H with i > j, created if absent.
Matrix6& offDiagonalBlock(VarNode& column, int row, std::size_t& num_blocks) {
  for (std::size_t q = 0; q < column.H_rows.size(); ++q) {
    if (column.H_rows[q] == row) return column.H_blocks[q];
  }
  column.H_rows.push_back(row);
  column.H_blocks.push_back(Matrix6::Zero());
  ++num_blocks;
  return column.H_blocks.back();
}

}  // namespace

VarNode& IncrementalSmoother::State::mutableNode(int j) {
  // Each journal record is counted only once complete: an allocation failing half way leaves
  // nothing for rollback() to restore wrongly (the node is not changed yet).
  if (journaling && static_cast<std::size_t>(j) < journal.num_nodes && journal_stamp[j] != stamp) {
    const std::size_t t = journal.touched.size();
    if (journal.saved.size() <= t) journal.saved.emplace_back();
    journal.saved[t].save(nodes[j]);
    journal.touched.push_back(j);
    journal_stamp[j] = stamp;
  }
  return nodes[j];
}

void IncrementalSmoother::State::installColumn(int j, const Matrix6& L_diag,
                                               const Matrix6& L_diag_inv, const Vector6& y,
                                               std::vector<int>& rows,
                                               std::vector<Matrix6>& blocks) {
  VarNode& nj = nodes[j];
  if (journaling && static_cast<std::size_t>(j) < journal.num_nodes && column_stamp[j] != stamp) {
    if (journal.columns.size() <= journal.num_columns) journal.columns.emplace_back();
    SavedColumn& saved = journal.columns[journal.num_columns];
    saved.position = j;
    saved.L_diag = nj.L_diag;
    saved.L_diag_inv = nj.L_diag_inv;
    saved.y = nj.y;
    std::swap(saved.L_rows, nj.L_rows);
    std::swap(saved.L_blocks, nj.L_blocks);
    ++journal.num_columns;
    column_stamp[j] = stamp;
  }
  nj.L_diag = L_diag;
  nj.L_diag_inv = L_diag_inv;
  nj.y = y;
  std::swap(nj.L_rows, rows);
  std::swap(nj.L_blocks, blocks);
}

void IncrementalSmoother::State::resizeWorkspaces() {
  const std::size_t n = nodes.size();
  if (slot_of_row.size() < n) slot_of_row.resize(n, -1);
  journal_stamp.resize(n, 0);
  column_stamp.resize(n, 0);
  seed_stamp.resize(n, 0);
  solve_stamp.resize(n, 0);
  plan_stamp.resize(n, 0);
}

std::vector<FactorId> IncrementalSmoother::State::factorsOn(const std::vector<int>& positions) {
  factor_stamp.resize(factors.size(), 0);
  ++factor_mark;
  std::vector<FactorId> found;
  for (int p : positions) {
    for (FactorId id : nodes[p].factors) {
      if (factor_stamp[id] == factor_mark) continue;
      factor_stamp[id] = factor_mark;
      found.push_back(id);
    }
  }
  return found;
}

void IncrementalSmoother::State::addSeed(int j) {
  if (seed_stamp[j] == stamp) return;
  seed_stamp[j] = stamp;
  seeds.push_back(j);
}

namespace {

/// accumulateFactor for the common case of 6-dimensional residuals on at most
/// kMaxSixBySixVariables 6-dimensional variables, with the block kernels (the dynamic-size
/// products pay Eigen's GEMM packing). Returns false, having changed nothing, for any other
/// shape.
constexpr std::uint32_t kMaxSixBySixVariables = 4;

bool accumulateSixBySix(IncrementalSmoother::State& s, const int* pos, std::uint32_t count,
                        double sign) {
  const LinearizedFactor& lin = s.linearized;
  if (lin.residual.size() != 6 || count > kMaxSixBySixVariables) return false;
  for (std::uint32_t a = 0; a < count; ++a) {
    if (lin.jacobians[a].rows() != 6 || lin.jacobians[a].cols() != 6) return false;
  }
  // H(a, c) += sign J_a^T J_c as the kernels' C -= A B^T with A = -sign J_a^T, B = J_c^T.
  Matrix6 J_transposed[kMaxSixBySixVariables];
  Matrix6 scaled[kMaxSixBySixVariables];
  for (std::uint32_t a = 0; a < count; ++a) {
    J_transposed[a] = Eigen::Map<const Matrix6>(lin.jacobians[a].data()).transpose();
    scaled[a] = -sign * J_transposed[a];
  }
  const Eigen::Map<const Vector6> r(lin.residual.data());
  for (std::uint32_t a = 0; a < count; ++a) {
    VarNode& na = s.mutableNode(pos[a]);
    s.addSeed(pos[a]);
    na.b.noalias() += scaled[a] * r;
    kernels::subtractProductTransposed(scaled[a], J_transposed[a], na.H_diag);
    for (std::uint32_t c = 0; c < count; ++c) {
      if (pos[c] >= pos[a]) continue;  // store H(a, c) for a > c in column c
      kernels::subtractProductTransposed(
          scaled[a], J_transposed[c],
          offDiagonalBlock(s.mutableNode(pos[c]), pos[a], s.num_H_blocks));
    }
  }
  return true;
}

}  // namespace

void IncrementalSmoother::State::accumulateFactor(FactorId id, double sign) {
  const FactorSlot& slot = factors[id];
  slot.factor->linearize(theta, linearized);
  if (!allFinite(linearized)) {
    throw NumericalError("IncrementalSmoother: factor " + std::to_string(id) + " on " +
                         slot.factor->keys().front().toString() +
                         " has a non-finite residual or Jacobian at the linearization point");
  }
  accumulateLinearized(id, sign);
}

void IncrementalSmoother::State::accumulateLinearized(FactorId id, double sign) {
  const FactorSlot& slot = factors[id];
  const int* pos = factor_positions.data() + slot.begin;
  if (accumulateSixBySix(*this, pos, slot.count, sign)) return;
  for (std::uint32_t a = 0; a < slot.count; ++a) {
    const MatrixX& Ja = linearized.jacobians[a];
    VarNode& na = mutableNode(pos[a]);
    addSeed(pos[a]);
    na.b.head(Ja.cols()).noalias() -= sign * (Ja.transpose() * linearized.residual);
    na.H_diag.topLeftCorner(Ja.cols(), Ja.cols()).noalias() += sign * (Ja.transpose() * Ja);
    for (std::uint32_t c = 0; c < slot.count; ++c) {
      if (pos[c] >= pos[a]) continue;  // store H(a, c) for a > c in column c
      const MatrixX& Jc = linearized.jacobians[c];
      Matrix6& block = offDiagonalBlock(mutableNode(pos[c]), pos[a], num_H_blocks);
      block.topLeftCorner(Ja.cols(), Jc.cols()).noalias() += sign * (Ja.transpose() * Jc);
    }
  }
}

void IncrementalSmoother::State::throwIndeterminant(int j) const {
  throw IndeterminantSystem("IncrementalSmoother: indeterminant linear system: variable " +
                            nodes[j].key.toString() +
                            " (or the whole graph, a gauge freedom) is not constrained; "
                            "did you forget a prior? (Or the system is numerically singular at "
                            "these values: a prior or measurement very far from them, e.g. 1e6 "
                            "m; start closer.)");
}

namespace {

/// Recomputes column j of L and y_j (left-looking). Appends j to the row structure of every
/// row that is new in the column. Throws IndeterminantSystem if the pivot block is singular.
void recomputeColumn(IncrementalSmoother::State& s, int j) {
  const VarNode& nj = s.nodes[j];
  s.acc_rows.clear();
  auto slot = [&s](int i) -> Matrix6& {
    if (s.slot_of_row[i] < 0) {
      s.slot_of_row[i] = static_cast<int>(s.acc_rows.size());
      s.acc_rows.push_back(i);
      if (s.acc_blocks.size() < s.acc_rows.size()) s.acc_blocks.emplace_back();
      s.acc_blocks[s.slot_of_row[i]].setZero();
    }
    return s.acc_blocks[s.slot_of_row[i]];
  };
  for (int i : nj.L_rows) slot(i);  // the structure only grows
  for (std::size_t q = 0; q < nj.H_rows.size(); ++q) slot(nj.H_rows[q]) += nj.H_blocks[q];
  Matrix6 D = nj.H_diag;
  Vector6 r = nj.b;
  for (int k : nj.row_struct) {
    const VarNode& nk = s.nodes[k];
    const auto it = std::lower_bound(nk.L_rows.begin(), nk.L_rows.end(), j);
    const std::size_t p = static_cast<std::size_t>(it - nk.L_rows.begin());
    const Matrix6& L_jk = nk.L_blocks[p];
    kernels::subtractProductTransposed(L_jk, L_jk, D);
    r.noalias() -= L_jk * nk.y;
    for (std::size_t q = p + 1; q < nk.L_rows.size(); ++q) {
      kernels::subtractProductTransposed(nk.L_blocks[q], L_jk, slot(nk.L_rows[q]));
    }
  }
  Matrix6 L_jj;
  bool positive = kernels::choleskyLower(D, L_jj);
  for (int e = 0; e < 6; ++e) {
    positive = positive && L_jj(e, e) * L_jj(e, e) > 1e-12 * nj.H_diag(e, e);
  }
  if (!positive) {
    for (int i : s.acc_rows) s.slot_of_row[i] = -1;
    s.throwIndeterminant(j);
  }
  const Matrix6 L_diag_inv = kernels::lowerTriangularInverse(L_jj);
  const Vector6 y = L_diag_inv * r;

  // The old rows took the first slots, so a row is new iff its slot is past them.
  const int old_count = static_cast<int>(nj.L_rows.size());
  std::sort(s.acc_rows.begin(), s.acc_rows.end());
  s.merged_rows.resize(s.acc_rows.size());
  s.merged_L.resize(s.acc_rows.size());
  for (std::size_t q = 0; q < s.acc_rows.size(); ++q) {
    const int i = s.acc_rows[q];
    const int acc_slot = s.slot_of_row[i];
    s.slot_of_row[i] = -1;
    s.merged_rows[q] = i;
    kernels::productTransposed(s.acc_blocks[acc_slot], L_diag_inv, s.merged_L[q]);
    if (acc_slot >= old_count) s.mutableNode(i).row_struct.push_back(j);
  }
  s.installColumn(j, L_jj, L_diag_inv, y, s.merged_rows, s.merged_L);
  s.num_L_blocks += s.acc_rows.size() - static_cast<std::size_t>(old_count);
}

}  // namespace

void IncrementalSmoother::State::refactor() {
  // Min-heap of positions: a column is computed after every descendant that changed.
  heap.clear();
  for (int j : seeds) {
    heap.push_back(j);
    solve_stamp[j] = stamp;
  }
  std::make_heap(heap.begin(), heap.end(), std::greater<int>());
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<int>());
    const int j = heap.back();
    heap.pop_back();
    recomputeColumn(*this, j);
    const VarNode& nj = nodes[j];
    if (!nj.L_rows.empty() && solve_stamp[nj.L_rows.front()] != stamp) {
      const int parent = nj.L_rows.front();
      solve_stamp[parent] = stamp;
      heap.push_back(parent);
      std::push_heap(heap.begin(), heap.end(), std::greater<int>());
    }
  }
}

void IncrementalSmoother::State::backSubstitute(const std::vector<int>& start, bool full) {
  // Max-heap: delta_j = L_jj^-T (y_j - sum_i L_ij^T delta_i) needs every delta_i above it.
  ++stamp;
  heap.clear();
  if (full) {
    for (std::size_t j = 0; j < nodes.size(); ++j) heap.push_back(static_cast<int>(j));
  } else {
    heap = start;
  }
  for (int j : heap) solve_stamp[j] = stamp;
  std::make_heap(heap.begin(), heap.end());
  const double threshold = params.wildfire_threshold;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const int j = heap.back();
    heap.pop_back();
    VarNode& nj = nodes[j];
    Vector6 r = nj.y;
    kernels::subtractTransposedGather(nj.L_blocks.data(), nj.L_rows.data(), nj.L_rows.size(),
                                      delta.data(), r);
    const Vector6 delta_j = nj.L_diag_inv.transpose() * r;
    const double change = maxAbs(delta_j - delta[j], 6);
    delta[j] = delta_j;
    if (!nj.relinearize_candidate && exceedsRelinearizeThreshold(delta_j, nj)) {
      nj.relinearize_candidate = true;
      candidates.push_back(j);
    }
    if (full || !(change > threshold)) continue;
    for (int k : nj.row_struct) {
      if (solve_stamp[k] == stamp) continue;
      solve_stamp[k] = stamp;
      heap.push_back(k);
      std::push_heap(heap.begin(), heap.end());
    }
  }
}

}  // namespace lcl::backend
