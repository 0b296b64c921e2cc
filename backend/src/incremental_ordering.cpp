// Reordering of IncrementalSmoother: constrained minimum degree (CSYMAMD) or METIS nested
// dissection on the block pattern of H with the newest variables last, then H permuted (or
// rebuilt from the factors after a removal) and L, y and delta rebuilt in full.
#include <algorithm>
#include <utility>

#include "fill_orderings.hpp"
#include "incremental_state.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

/// The block pattern of H with both triangles, the variables inserted at or after
/// `first_recent` (the newest always among them) constrained last.
ordering::BlockPattern blockPattern(const std::vector<VarNode>& nodes, std::size_t first_recent) {
  const int n = static_cast<int>(nodes.size());
  ordering::BlockPattern pattern;
  std::vector<int> count(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    for (int i : nodes[j].H_rows) {
      ++count[i];
      ++count[j];
    }
  }
  pattern.column_start.assign(n + 1, 0);
  for (int j = 0; j < n; ++j) pattern.column_start[j + 1] = pattern.column_start[j] + count[j];
  pattern.rows.resize(static_cast<std::size_t>(pattern.column_start[n]));
  std::vector<int> next(pattern.column_start.begin(), pattern.column_start.end() - 1);
  for (int j = 0; j < n; ++j) {
    for (int i : nodes[j].H_rows) {
      pattern.rows[next[j]++] = i;
      pattern.rows[next[i]++] = j;
    }
  }
  pattern.constraint.resize(n);
  for (int j = 0; j < n; ++j) pattern.constraint[j] = nodes[j].serial >= first_recent ? 1 : 0;
  return pattern;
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

std::vector<int> IncrementalSmoother::State::chooseOrdering() {
  using Reordering = IncrementalSmootherParams::Reordering;
  const auto recent = static_cast<std::size_t>(params.recent_variables_last);
  const ordering::BlockPattern pattern =
      blockPattern(nodes, next_serial > recent ? next_serial - recent : 0);
  const auto order = [&](Reordering method) {
    return method == Reordering::kConstrainedMetis ? ordering::nestedDissection(pattern)
                                                   : ordering::minimumDegree(pattern);
  };
  Reordering method = params.reordering;
  if (method == Reordering::kCheaperConstrained) {
    // METIS takes several times as long as CSYMAMD (about 5 ms against 1 ms on torus3D), so
    // the two are compared at every fourth reordering; in between the last winner is used.
    constexpr int kReorderingsPerComparison = 4;
    if (reorderings_until_comparison > 0) {
      --reorderings_until_comparison;
      method = cheaper_reordering;
    } else {
      std::vector<int> minimum_degree = ordering::minimumDegree(pattern);
      std::vector<int> dissection = ordering::nestedDissection(pattern);
      if (minimum_degree.empty() || dissection.empty()) {
        return minimum_degree.empty() ? dissection : minimum_degree;
      }
      const bool dissection_cheaper = predictedRankUpdateBlocks(pattern, dissection) <
                                      predictedRankUpdateBlocks(pattern, minimum_degree);
      cheaper_reordering =
          dissection_cheaper ? Reordering::kConstrainedMetis : Reordering::kConstrainedColamd;
      reorderings_until_comparison = kReorderingsPerComparison - 1;
      return dissection_cheaper ? dissection : minimum_degree;
    }
  }
  std::vector<int> perm = order(method);
  if (!perm.empty()) return perm;
  return order(method == Reordering::kConstrainedMetis ? Reordering::kConstrainedColamd
                                                       : Reordering::kConstrainedMetis);
}

double IncrementalSmoother::State::predictedRankUpdateBlocks(const ordering::BlockPattern& pattern,
                                                             const std::vector<int>& perm) const {
  const std::vector<double> path = ordering::pathBlocks(pattern, perm);
  double blocks = 0.0;
  for (FactorId id = first_factor_since_order; id < factors.size(); ++id) {
    const FactorSlot& slot = factors[id];
    if (!slot.factor) continue;
    // A factor's variables form a clique in H, so the others are ancestors of the one ordered
    // first: the longest of their paths is that one's.
    double longest = 0.0;
    for (std::uint32_t q = 0; q < slot.count; ++q) {
      longest = std::max(longest, path[factor_positions[slot.begin + q]]);
    }
    blocks += longest;
  }
  return blocks;
}

bool IncrementalSmoother::State::reorderDue() const {
  return params.reordering != IncrementalSmootherParams::Reordering::kNatural && num_H_blocks > 0 &&
         fill_at_last_order > 0 && fill() > params.fill_growth_for_reorder * fill_at_last_order;
}

bool IncrementalSmoother::State::reorder(const std::vector<RelinearizationMove>& moves) {
  if (nodes.size() < 2) return false;
  const std::vector<int> perm = chooseOrdering();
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
  // Copies first: an allocation failing here leaves everything as it was.
  std::vector<int> old_factor_positions = factor_positions;
  const std::vector<int> old_candidates = candidates;
  std::vector<VarNode> old_nodes = std::exchange(nodes, std::move(fresh));
  std::vector<Vector6> old_delta = std::exchange(delta, std::move(fresh_delta));
  candidates.clear();  // keeps its capacity: the back-substitution below must not allocate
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
  first_factor_since_order = factors.size();
  return true;
}

}  // namespace lcl::backend
