#pragma once
// Private state of IncrementalSmoother: the block normal equations H delta = b at theta, their
// block Cholesky factor L (one 6x6 block column per variable, rows sorted), the forward
// solution y = L^-1 b and delta = L^-T y. Variables with fewer than 6 tangent entries are padded:
// the padded entries have H = I, b = 0 and no coupling, so their delta stays 0.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fill_orderings.hpp"
#include "lcl/backend/incremental_smoother.hpp"

namespace lcl::backend {

/// Largest |v[e]| over the first `dim` entries (the variable's own tangent, padding excluded).
inline double maxAbs(const Vector6& v, int dim) {
  double largest = 0;
  for (int e = 0; e < dim; ++e) largest = std::max(largest, std::abs(v[e]));
  return largest;
}

/// One variable: its column of H (lower part), of L, and its row structure in L.
struct VarNode {
  Key key;
  std::size_t serial = 0;  // insertion count: larger is newer
  int dim = 6;
  Value theta;  // linearization point
  Vector6 y = Vector6::Zero();
  Vector6 b = Vector6::Zero();  // -J^T r summed over the factors
  Matrix6 H_diag = Matrix6::Zero();
  std::vector<int> H_rows;  // positions i > j with H(i, j) structurally nonzero
  std::vector<Matrix6> H_blocks;
  Matrix6 L_diag = Matrix6::Identity();  // lower triangular
  Matrix6 L_diag_inv = Matrix6::Identity();
  std::vector<int> L_rows;  // sorted positions i > j; L_rows[0] is the elimination-tree parent
  std::vector<Matrix6> L_blocks;
  std::vector<int> row_struct;    // positions k < j with L(j, k) structurally nonzero
  std::vector<FactorId> factors;  // active factors on this variable
  bool relinearize_candidate = false;
  /// Per tangent entry (the params' scalar, or its symbol's vector).
  Vector6 relinearize_threshold = Vector6::Constant(0.1);
};

/// Whether `delta` of `node` moves an entry past its relinearization threshold.
inline bool exceedsRelinearizeThreshold(const Vector6& delta, const VarNode& node) {
  for (int e = 0; e < node.dim; ++e) {
    if (std::abs(delta[e]) > node.relinearize_threshold[e]) return true;
  }
  return false;
}

/// A linearization point to move: theta at `position` becomes theta ⊕ delta.
struct RelinearizationMove {
  int position = 0;
  Vector6 delta;
};

struct FactorSlot {
  FactorPtr factor;         // null once removed
  std::uint32_t begin = 0;  // into State::factor_positions
  std::uint32_t count = 0;
};

/// The parts of a node other than its column of L (and y), as before an update: what
/// mutableNode() changes. The column is journaled apart, by installColumn().
struct SavedNode {
  Value theta;
  Vector6 b;
  Matrix6 H_diag;
  std::vector<int> H_rows;
  std::vector<Matrix6> H_blocks;
  std::vector<int> row_struct;
  std::vector<FactorId> factors;
  bool relinearize_candidate = false;

  void save(const VarNode& node) {
    theta = node.theta;
    b = node.b;
    H_diag = node.H_diag;
    H_rows = node.H_rows;
    H_blocks = node.H_blocks;
    row_struct = node.row_struct;
    factors = node.factors;
    relinearize_candidate = node.relinearize_candidate;
  }
  void restore(VarNode& node) const {
    node.theta = theta;
    node.b = b;
    node.H_diag = H_diag;
    node.H_rows = H_rows;
    node.H_blocks = H_blocks;
    node.row_struct = row_struct;
    node.factors = factors;
    node.relinearize_candidate = relinearize_candidate;
  }
};

/// The factor data of one column (L, its diagonal inverse, y), as before an update.
struct SavedColumn {
  int position = 0;
  Matrix6 L_diag;
  Matrix6 L_diag_inv;
  Vector6 y;
  std::vector<int> L_rows;
  std::vector<Matrix6> L_blocks;
};

/// Undo log of one update: copies of every pre-existing node but its column before its first
/// change, and of the factor data of every pre-existing column before it is first rewritten
/// (kept apart: rewriting a column is the common change and its vectors are swapped in, not
/// copied).
struct Journal {
  std::vector<int> touched;
  std::vector<SavedNode> saved;  // capacity reused between updates
  std::vector<SavedColumn> columns;
  std::size_t num_columns = 0;
  std::size_t num_nodes = 0;
  std::size_t next_serial = 0;
  std::size_t num_factor_slots = 0;
  std::size_t num_factor_positions = 0;
  std::size_t num_active_factors = 0;
  std::size_t update_count = 0;
  std::vector<std::pair<FactorId, FactorPtr>> removed;
  std::vector<std::pair<int, Vector6>> deltas;  // reset by relinearization
  std::vector<int> candidates;
  std::size_t num_H_blocks = 0;
  std::size_t num_L_blocks = 0;
};

struct IncrementalSmoother::State {
  IncrementalSmootherParams params;
  std::vector<VarNode> nodes;  // by position in the ordering
  std::vector<Vector6> delta;  // by position; apart from the nodes for back-substitution's reads
  std::unordered_map<Key, int> position;
  Values theta;  // mirror of nodes[*].theta for Factor::linearize
  std::vector<FactorSlot> factors;
  std::vector<int> factor_positions;
  std::size_t num_active_factors = 0;
  std::size_t update_count = 0;
  std::size_t next_serial = 0;
  std::vector<int> candidates;  // positions with relinearize_candidate set
  std::size_t num_H_blocks = 0;
  std::size_t num_L_blocks = 0;
  double fill_at_last_order = 0;             // num_L_blocks / num_H_blocks right after ordering
  bool factors_removed_since_order = false;  // H may hold structural zeros
  FactorId first_factor_since_order = 0;     // the factors the next ordering is chosen for
  // kCheaperConstrained: the ordering that won the last comparison, and how many reorderings
  // use it before the next comparison.
  IncrementalSmootherParams::Reordering cheaper_reordering =
      IncrementalSmootherParams::Reordering::kConstrainedColamd;
  int reorderings_until_comparison = 0;

  // Undo log and per-update marks (stamps avoid O(n) clears). 64 bits: a few stamps per update
  // would wrap 32 bits within months of a 100 Hz localization service, and a mark left from
  // 2^32 steps before would then look current.
  Journal journal;
  bool journaling = false;
  std::uint64_t stamp = 1;
  std::vector<std::uint64_t> journal_stamp, column_stamp, seed_stamp, solve_stamp, plan_stamp;
  std::vector<std::uint64_t> factor_stamp;  // marks of factorsOn(), apart from `stamp`
  std::uint64_t factor_mark = 0;

  // Workspaces, kept between updates so that steady state does not allocate.
  LinearizedFactor linearized;
  std::vector<int> slot_of_row;
  std::vector<int> acc_rows;
  std::vector<Matrix6> acc_blocks;
  std::vector<int> heap;
  std::vector<int> seeds;
  std::vector<int> w_order, w_rows, merged_rows;
  std::vector<Matrix6> w_blocks, merged_L, merged_W;
  /// New factors go into L by rankUpdate() in this update (no removal, no relinearization).
  bool rank_mode = false;
  std::size_t rank_updated_columns = 0;  // in this update, with repeats

  /// The node at `j`, journaled before its first change in the current update.
  VarNode& mutableNode(int j);
  /// Replaces the factor data of column j (journaled the first time in an update): swaps in
  /// `rows` and `blocks`, which come back holding spare buffers.
  void installColumn(int j, const Matrix6& L_diag, const Matrix6& L_diag_inv, const Vector6& y,
                     std::vector<int>& rows, std::vector<Matrix6>& blocks);
  /// Grows the per-position arrays to the number of nodes.
  void resizeWorkspaces();
  /// Adds `sign` times the linearization of factor `id` at theta to H and b; marks its
  /// variables as seeds. Throws NumericalError for a non-finite linearization.
  void accumulateFactor(FactorId id, double sign);
  /// accumulateFactor() with factor `id`'s linearization already in `linearized`.
  void accumulateLinearized(FactorId id, double sign);
  /// The active factors on the variables at `positions`, each once.
  std::vector<FactorId> factorsOn(const std::vector<int>& positions);
  /// Marks position `j` as a variable whose column of H changed.
  void addSeed(int j);
  /// Adds the factor just linearized (its variables at `pos`) to the columns of L and y of
  /// the pre-existing variables by a rank update along the elimination-tree path; the
  /// columns of new variables are left to refactor(). False (nothing changed) if its residual has
  /// more than 6 entries.
  bool rankUpdate(const int* pos, std::uint32_t count);
  /// Whether adding `new_factors` by rankUpdate() takes fewer block products than
  /// recomputing the union of their paths, estimated on the current structure.
  bool rankUpdatesCheaper(const std::vector<FactorPtr>& new_factors);
  /// Recomputes the columns of L (and y) of every ancestor of the seeds.
  void refactor();
  /// Recomputes delta from the root down, starting from `start` and spreading below while the
  /// change exceeds the wildfire threshold (`full`: every position).
  void backSubstitute(const std::vector<int>& start, bool full);
  /// Blocks of L per block of H.
  double fill() const {
    return static_cast<double>(num_L_blocks) / static_cast<double>(num_H_blocks);
  }
  /// The reordering's new-to-old permutation by `params.reordering` (the other ordering if
  /// that one fails), or empty if both failed. kCheaperConstrained compares the two at every
  /// fourth call and updates its choice even if the reorder then fails.
  std::vector<int> chooseOrdering();
  /// Nonzero blocks of L on the elimination-tree paths of the factors added since the last
  /// ordering (from each one's first variable) in the ordering `perm` of `pattern`.
  double predictedRankUpdateBlocks(const ordering::BlockPattern& pattern,
                                   const std::vector<int>& perm) const;
  /// Whether the ordering is due: constrained reordering chosen and the fill grown by
  /// `fill_growth_for_reorder` since the last ordering.
  bool reorderDue() const;
  /// Recomputes a fill-reducing ordering with the newest variables last and rebuilds the factor,
  /// after moving the linearization points by `moves` (H is permuted and only the factors on
  /// moved variables relinearized, unless a factor was removed since the last ordering: then
  /// every factor is). Returns false (state unchanged but for the choice of chooseOrdering(),
  /// the moves not made) if the rebuilt factor would be singular or a factor throws.
  bool reorder(const std::vector<RelinearizationMove>& moves);
  /// Throws IndeterminantSystem for the column at `j`.
  [[noreturn]] void throwIndeterminant(int j) const;
};

}  // namespace lcl::backend
