#pragma once
/// @file incremental_smoother.hpp
/// An iSAM2-like incremental smoother over a nonlinear factor graph.
///
/// Contract:
/// - `update(new_factors, new_values, factors_to_remove)` adds variables (with their initial
///   values), adds and removes factors, and brings the estimate up to date. Every argument is
///   validated before any state changes; on any exception (typed `lcl::` errors for bad input,
///   `IndeterminantSystem` when the linear system is singular, e.g. a variable left without a
///   constraint) the smoother is left exactly as before the call.
/// - The linear system is the Gauss-Newton normal equations `H delta = b` at the linearization
///   point `theta`, with `H = sum J^T J` over the whitened factor Jacobians (factor.hpp). It is
///   kept factored as `H = L L^T` in 6x6 blocks (one block column per variable, in an ordering
///   that keeps the newest variables last). An update changes only the block columns that are
///   ancestors, in the elimination tree, of the variables whose rows of `H` changed, by a rank
///   update for new factors or by recomputation; untouched columns keep their numbers. See
///   docs/math/incremental_smoother.md.
/// - Fluid relinearization: every `relinearize_skip` updates, a variable whose current `delta`
///   has an entry above `relinearize_threshold` moves its linearization point to `theta ⊕ delta`
///   and its factors are relinearized.
/// - Partial back-substitution: `delta` is recomputed from the root down, and only below the
///   variables whose `delta` changed by more than `wildfire_threshold`.
/// - The estimate is `theta ⊕ delta` (right perturbation, conventions.hpp).
///
/// Variables may be SE3, SO3 or vectors of 1, 2, 3 or 6 entries (at most 6 tangent entries).
/// The class is not thread-safe; const methods may be called concurrently with each other.

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "lcl/core/factor.hpp"
#include "lcl/core/values.hpp"

namespace lcl::backend {

/// Index of a factor inside one IncrementalSmoother, returned by `update()`; never reused.
using FactorId = std::size_t;

struct IncrementalSmootherParams {
  /// A variable whose delta has an entry (rad for rotations, m for translations) larger than
  /// this is relinearized. Must be > 0.
  double relinearize_threshold = 0.1;
  /// Per-entry thresholds for the variables of one key symbol, in their tangent order, in place
  /// of `relinearize_threshold` (GTSAM's per-type thresholds): e.g. {'x', [0.05 0.05 0.05 0.2
  /// 0.2 0.2]} for SE3 poses, rad then m. Entries > 0; a vector must have the tangent dimension
  /// of every variable of its symbol (checked when one is added).
  std::map<char, VectorX> relinearize_thresholds;
  /// Check for relinearization every k-th update (k >= 1).
  int relinearize_skip = 1;
  /// Partial back-substitution stops below variables whose delta changed by at most this
  /// (max abs entry, rad / m). 0 recomputes every delta that depends on a changed one. >= 0.
  double wildfire_threshold = 1e-3;

  /// How new factors enter L in updates that remove no factor and relinearize no variable
  /// (the others recompute the affected columns). The factor is the same up to rounding.
  enum class FactorInsertion {
    /// Whichever of the two below takes fewer block products on the current structure.
    kCheaper,
    /// A block rank update along each factor's elimination-tree path: about 4 block products
    /// per nonzero block of each column on the path, per factor.
    kRankUpdate,
    /// Recompute the columns on the union of the paths (left-looking): about one block
    /// product per block of the descendants' columns at and below each column's row.
    kRecompute,
  };
  FactorInsertion factor_insertion = FactorInsertion::kCheaper;

  /// Ordering of the variables in the factorization.
  /// The constrained ones keep the `recent_variables_last` newest variables last and are
  /// recomputed (and the factor rebuilt) when the fill has grown by `fill_growth_for_reorder`,
  /// at the end of the update before the next relinearization step; the rebuild makes that
  /// step's moves of the linearization point first.
  enum class Reordering {
    /// Whichever of the two below predicts fewer block products for rank-updating the factors
    /// added since the last ordering (their elimination-tree paths in each ordering), compared
    /// at every fourth reorder; in between the last one chosen.
    kCheaperConstrained,
    /// Constrained minimum degree (SuiteSparse CSYMAMD).
    kConstrainedColamd,
    /// METIS nested dissection (through CHOLMOD), the newest variables then moved last (in
    /// METIS's order): a shallower elimination tree on graphs with long loops (parking-garage).
    kConstrainedMetis,
    /// Insertion order, never changed: newest last. Optimal for chains with few loops.
    kNatural,
  };
  Reordering reordering = Reordering::kCheaperConstrained;
  /// Reorder when the number of nonzero blocks of L per block of H has grown by this factor
  /// since the last ordering (> 1).
  double fill_growth_for_reorder = 1.2;
  /// How many of the newest variables the reordering keeps at the end (>= 1): new factors
  /// mostly touch recent variables, and a variable near the end has a short path to the root.
  int recent_variables_last = 10;

  /// Throws lcl::InvalidArgument naming the field and its value.
  void validate() const;
};

/// What one `update()` did.
struct UpdateResult {
  /// Ids of the factors added, in the order of `new_factors`.
  std::vector<FactorId> new_factor_ids;
  /// Variables whose linearization point moved in this update.
  std::size_t variables_relinearized = 0;
  /// Block columns of L changed in this update (recomputed or rank-updated; all of them when
  /// the update reordered).
  std::size_t variables_reeliminated = 0;
  /// Column rank updates made in this update (one per column on each new factor's path).
  std::size_t variables_rank_updated = 0;
  /// Whether the ordering was recomputed (and the whole factor rebuilt).
  bool reordered = false;
  /// Wall time of the update (s).
  double time_s = 0;
};

class IncrementalSmoother {
 public:
  explicit IncrementalSmoother(IncrementalSmootherParams params = {});
  ~IncrementalSmoother();
  /// A moved-from smoother may only be destroyed or assigned to.
  IncrementalSmoother(IncrementalSmoother&&) noexcept;
  IncrementalSmoother& operator=(IncrementalSmoother&&) noexcept;
  IncrementalSmoother(const IncrementalSmoother&) = delete;
  IncrementalSmoother& operator=(const IncrementalSmoother&) = delete;

  /// Adds `new_values` (keys not yet in the smoother), adds `new_factors` (every key known
  /// after this call) and removes `factors_to_remove` (ids returned earlier, not removed yet).
  /// Throws DuplicateKey, KeyNotFound, InvalidArgument (unknown or repeated factor id, null
  /// factor, a key repeated in one factor, a variable of more than 6 tangent entries),
  /// NumericalError (a non-finite value, residual or Jacobian), IndeterminantSystem (a
  /// singular system, message names the variable); the state is then unchanged.
  /// `update()` with no arguments runs one more step on what is there (relinearization when
  /// due, back-substitution).
  UpdateResult update(const std::vector<FactorPtr>& new_factors = {}, const Values& new_values = {},
                      const std::vector<FactorId>& factors_to_remove = {});

  /// Moves every variable's linearization point to its estimate and relinearizes every factor
  /// on them (iSAM2's force_relinearize): a Gauss-Newton step on the whole graph, costing about
  /// a rebuild of the factor. Updates relinearize only the variables whose delta passes
  /// `relinearize_threshold`, so they can rest short of the optimum: on small corrections, and
  /// with robust kernels, whose weights are those of the last linearization (a down-weighted
  /// loop closure then stays down-weighted). Repeated until the estimate stops moving, this
  /// reaches the batch optimum. Throws what update() throws; the state is then unchanged.
  UpdateResult relinearizeAll();

  /// The current estimate `theta ⊕ delta` of every variable.
  Values estimate() const;
  /// The current estimate of `key` as a T; throws KeyNotFound / TypeMismatch.
  template <class T>
  T estimate(Key key) const {
    const Value value = estimateValue(key);
    const T* typed = std::get_if<T>(&value);
    if (!typed) throwTypeMismatch(key, value, typeNameOf<T>());
    return *typed;
  }
  /// The current estimate of `key` whatever its type; throws KeyNotFound.
  Value estimateValue(Key key) const;

  /// Marginal covariance of `key` in its tangent (SE3: [omega; v], rad / m) under the current
  /// linearization: the block of `H^-1`. Cost is proportional to the path from the variable to
  /// the root of the elimination tree: one 6x6 inverse for the last variable in the ordering
  /// (the newest, or right after a reorder one of the `recent_variables_last` newest). Throws
  /// KeyNotFound.
  MatrixX marginalCovariance(Key key) const;

  std::size_t numVariables() const;
  /// Factors currently in the smoother (added and not removed).
  std::size_t numFactors() const;
  /// Objective at the current estimate: `sum of factor errors`, same as FactorGraph::error.
  double error() const;
  /// The factor with id `id`; throws InvalidArgument if unknown or removed.
  const FactorPtr& factor(FactorId id) const;
  /// Nonzero 6x6 blocks in L (memory and cost indicator).
  std::size_t numFactorBlocks() const;

  const IncrementalSmootherParams& params() const;

  /// Opaque implementation, defined in backend/src/incremental_state.hpp.
  struct State;

 private:
  [[noreturn]] static void throwTypeMismatch(Key key, const Value& held, const char* wanted);

  std::unique_ptr<State> state_;
};

/// Result of replaying a graph one vertex at a time.
struct ReplayResult {
  Values values;                  ///< final estimate
  double total_time_s = 0;        ///< sum of update times (s)
  std::vector<double> update_ms;  ///< time of each update (ms)
  double final_error = 0;         ///< objective at `values`
  int settle_updates = 0;         ///< relinearizeAll() steps after the last vertex
  bool settled = false;           ///< the estimate stopped moving within `max_settle_updates`
};

/// Called after each vertex's update of a replay with the vertices replayed so far and in all
/// (progress output; an exception it throws ends the replay and passes to the caller).
using ReplayCallback = std::function<void(std::size_t vertices_done, std::size_t vertices)>;

/// Replays a pose graph the way iSAM2 benchmarks do: vertices in increasing key order, one
/// update() per vertex with every factor whose keys are all known by then; `anchor_factors`
/// (e.g. a prior on the first vertex) go in with the first vertex they can. A new vertex starts
/// at `estimate(ref) * initial(ref)^-1 * initial(new)` for its newest already-known neighbour
/// `ref` (the chained odometry when `initial` is chained odometry), or at `initial(new)` when it
/// has none or is not SE3. A later vertex with no factor to an earlier one (cubicle.g2o has one)
/// gets an empty update and goes in with the first factor on it, placed by the relative pose in
/// `initial` to that update's vertex: the smoother rejects a variable without factors as
/// indeterminant, where iSAM2 leaves it out of the linear system. After the last vertex, up to
/// `max_settle_updates` relinearizeAll() steps follow, until no variable moves by more than
/// 1e-12 in any tangent component (times the largest translation coordinate, when that is over
/// 1 m): they take the estimate to the batch optimum (the iSAM2 benchmarks use none: the
/// default 0). Throws what update() throws.
ReplayResult replayIncrementally(const std::vector<FactorPtr>& factors, const Values& initial,
                                 const std::vector<FactorPtr>& anchor_factors,
                                 const IncrementalSmootherParams& params = {},
                                 int max_settle_updates = 0, const ReplayCallback& on_vertex = {});

}  // namespace lcl::backend
