// Reordering of IncrementalSmoother: constrained minimum degree (CSYMAMD) on the block pattern
// of H with the newest variables forced last, then H permuted (or rebuilt from the factors after
// a removal) and L, y and delta rebuilt in full.
#include <ccolamd.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "incremental_state.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

/// New-to-old permutation of the positions, or empty if CSYMAMD failed.
std::vector<int> constrainedOrdering(const std::vector<VarNode>& nodes, std::size_t first_recent) {
  const int n = static_cast<int>(nodes.size());
  std::vector<int> count(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    for (int i : nodes[j].H_rows) {
      ++count[i];
      ++count[j];
    }
  }
  std::vector<int> p(n + 1, 0);
  for (int j = 0; j < n; ++j) p[j + 1] = p[j] + count[j];
  std::vector<int> A(static_cast<std::size_t>(p[n]));
  std::vector<int> next(p.begin(), p.end() - 1);
  for (int j = 0; j < n; ++j) {
    for (int i : nodes[j].H_rows) {
      A[next[j]++] = i;
      A[next[i]++] = j;
    }
  }
  // The variables inserted at or after `first_recent` (the newest always among them) are
  // eliminated last.
  std::vector<int> cmember(n, 0);
  for (int j = 0; j < n; ++j) cmember[j] = nodes[j].serial >= first_recent ? 1 : 0;
  std::vector<int> perm(n + 1);
  int stats[CCOLAMD_STATS];
  if (!csymamd(n, A.data(), p.data(), perm.data(), nullptr, stats, &std::calloc, &std::free,
               cmember.data(), 0)) {
    return {};
  }
  perm.resize(n);
  return perm;
}

/// Moves the off-diagonal blocks of H from the columns of `old_nodes` to those of `fresh` (the
/// same variables at `new_position`): block (i, j) stays below the diagonal, transposed when
/// the two variables swap order.
void permuteOffDiagonal(const std::vector<VarNode>& old_nodes, const std::vector<int>& new_position,
                        std::vector<VarNode>& fresh) {
  for (std::size_t j = 0; j < old_nodes.size(); ++j) {
    const VarNode& old = old_nodes[j];
    const int pj = new_position[j];
    for (std::size_t q = 0; q < old.H_rows.size(); ++q) {
      const int pi = new_position[old.H_rows[q]];
      VarNode& column = fresh[std::min(pi, pj)];
      column.H_rows.push_back(std::max(pi, pj));
      if (pi > pj) {
        column.H_blocks.push_back(old.H_blocks[q]);
      } else {
        column.H_blocks.push_back(old.H_blocks[q].transpose());
      }
    }
  }
}

}  // namespace

bool IncrementalSmoother::State::reorderDue() const {
  return params.reordering == IncrementalSmootherParams::Reordering::kConstrainedColamd &&
         num_H_blocks > 0 && fill_at_last_order > 0 &&
         fill() > params.fill_growth_for_reorder * fill_at_last_order;
}

bool IncrementalSmoother::State::reorder(const std::vector<RelinearizationMove>& moves) {
  if (nodes.size() < 2) return false;
  const auto recent = static_cast<std::size_t>(params.recent_variables_last);
  const std::vector<int> perm =
      constrainedOrdering(nodes, next_serial > recent ? next_serial - recent : 0);
  if (perm.empty()) return false;
  const int n = static_cast<int>(nodes.size());
  std::vector<int> new_position(n);
  for (int p = 0; p < n; ++p) new_position[perm[p]] = p;

  // Without removed factors H is only permuted (no relinearization but on the moved
  // variables); with them it is rebuilt from the factors, which drops their structural zeros.
  const bool rebuild_H = factors_removed_since_order;
  std::vector<VarNode> fresh(n);
  std::vector<Vector6> fresh_delta(n);
  for (int p = 0; p < n; ++p) {
    fresh_delta[p] = delta[perm[p]];
    const VarNode& old = nodes[perm[p]];
    VarNode& node = fresh[p];
    node.key = old.key;
    node.serial = old.serial;
    node.dim = old.dim;
    node.relinearize_threshold = old.relinearize_threshold;
    node.theta = old.theta;
    node.factors = old.factors;
    if (rebuild_H) {
      for (int e = node.dim; e < 6; ++e) node.H_diag(e, e) = 1.0;
    } else {
      node.H_diag = old.H_diag;
      node.b = old.b;
    }
  }
  if (!rebuild_H) permuteOffDiagonal(nodes, new_position, fresh);
  std::vector<VarNode> old_nodes = std::exchange(nodes, std::move(fresh));
  std::vector<Vector6> old_delta = std::exchange(delta, std::move(fresh_delta));
  std::vector<int> old_factor_positions = factor_positions;
  const std::vector<int> old_candidates = std::exchange(candidates, {});
  const std::size_t old_H = num_H_blocks, old_L = num_L_blocks;
  for (int& p : factor_positions) p = new_position[p];
  for (int p = 0; p < n; ++p) position[nodes[p].key] = p;
  num_L_blocks = static_cast<std::size_t>(n);
  if (rebuild_H) num_H_blocks = static_cast<std::size_t>(n);
  journaling = false;
  ++stamp;
  seeds.clear();
  try {
    std::vector<int> moved;
    for (const RelinearizationMove& move : moves) moved.push_back(new_position[move.position]);
    const std::vector<FactorId> relinearized =
        rebuild_H ? std::vector<FactorId>{} : factorsOn(moved);
    for (FactorId id : relinearized) accumulateFactor(id, -1.0);
    for (const RelinearizationMove& move : moves) {
      VarNode& node = nodes[new_position[move.position]];
      node.theta = retract(node.theta, move.delta.head(node.dim));
      theta.update(node.key, node.theta);
    }
    for (FactorId id : relinearized) accumulateFactor(id, +1.0);
    for (FactorId id = 0; rebuild_H && id < factors.size(); ++id) {
      if (factors[id].factor) accumulateFactor(id, +1.0);
    }
    for (int p = 0; p < n; ++p) addSeed(p);
    refactor();
  } catch (...) {
    // Also what a user factor's linearize() may throw: this runs after the update's undo log
    // has closed, so the state goes back here and the moves are left to the step, which
    // throws again under the log.
    nodes = std::move(old_nodes);
    delta = std::move(old_delta);
    factor_positions = std::move(old_factor_positions);
    candidates = old_candidates;
    for (int p = 0; p < n; ++p) position[nodes[p].key] = p;
    for (const RelinearizationMove& move : moves) {
      theta.update(nodes[move.position].key, nodes[move.position].theta);
    }
    num_H_blocks = old_H;
    num_L_blocks = old_L;
    for (int& slot : slot_of_row) slot = -1;
    return false;
  }
  backSubstitute({}, true);
  fill_at_last_order = fill();
  factors_removed_since_order = false;
  return true;
}

}  // namespace lcl::backend
