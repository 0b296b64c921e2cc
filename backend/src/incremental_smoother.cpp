// IncrementalSmoother::update: validate, then (under an undo log) add variables, remove factors,
// relinearize, add factors, refactor the affected columns; then back-substitute.
#include "lcl/backend/incremental_smoother.hpp"

#include <algorithm>
#include <chrono>
#include <new>
#include <string>
#include <unordered_set>

#include "incremental_state.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

std::string factorName(std::size_t index, const Factor& factor) {
  std::string name = "new factor " + std::to_string(index) + " (keys";
  for (Key key : factor.keys()) name += " " + key.toString();
  return name + ")";
}

}  // namespace

void IncrementalSmootherParams::validate() const {
  if (!(relinearize_threshold > 0)) {
    throw InvalidArgument("IncrementalSmootherParams.relinearize_threshold must be > 0, got " +
                          numberForMessage(relinearize_threshold));
  }
  for (const auto& [symbol, thresholds] : relinearize_thresholds) {
    if (thresholds.size() >= 1 && thresholds.size() <= 6 && thresholds.allFinite() &&
        thresholds.minCoeff() > 0) {
      continue;
    }
    std::string entries;
    for (Eigen::Index e = 0; e < thresholds.size(); ++e) {
      entries += (e ? " " : "") + numberForMessage(thresholds[e]);
    }
    throw InvalidArgument(std::string("IncrementalSmootherParams.relinearize_thresholds['") +
                          symbol + "'] must have 1 to 6 finite entries > 0, got [" + entries + "]");
  }
  if (relinearize_skip < 1) {
    throw InvalidArgument("IncrementalSmootherParams.relinearize_skip must be >= 1, got " +
                          std::to_string(relinearize_skip));
  }
  if (!(wildfire_threshold >= 0)) {
    throw InvalidArgument("IncrementalSmootherParams.wildfire_threshold must be >= 0, got " +
                          numberForMessage(wildfire_threshold));
  }
  if (recent_variables_last < 1) {
    throw InvalidArgument("IncrementalSmootherParams.recent_variables_last must be >= 1, got " +
                          std::to_string(recent_variables_last));
  }
  if (!(fill_growth_for_reorder > 1)) {
    throw InvalidArgument("IncrementalSmootherParams.fill_growth_for_reorder must be > 1, got " +
                          numberForMessage(fill_growth_for_reorder));
  }
}

IncrementalSmoother::IncrementalSmoother(IncrementalSmootherParams params)
    : state_(std::make_unique<State>()) {
  params.validate();
  state_->params = params;
}
IncrementalSmoother::~IncrementalSmoother() = default;
IncrementalSmoother::IncrementalSmoother(IncrementalSmoother&&) noexcept = default;
IncrementalSmoother& IncrementalSmoother::operator=(IncrementalSmoother&&) noexcept = default;

namespace {

/// Every check that can be made before any state changes.
void validateUpdate(const IncrementalSmoother::State& s, const std::vector<FactorPtr>& new_factors,
                    const Values& new_values, const std::vector<FactorId>& factors_to_remove) {
  for (const auto& [key, value] : new_values) {
    if (s.position.count(key)) {
      throw DuplicateKey("IncrementalSmoother::update: variable " + key.toString() +
                         " already exists; new_values may only hold new variables");
    }
    if (!isFinite(value)) {
      throw NumericalError("IncrementalSmoother::update: value of " + key.toString() +
                           " is not finite");
    }
    if (tangentDim(value) > 6) {
      throw InvalidArgument("IncrementalSmoother::update: variable " + key.toString() +
                            " has more than 6 tangent entries");
    }
    const auto thresholds = s.params.relinearize_thresholds.find(key.symbol());
    if (thresholds != s.params.relinearize_thresholds.end() &&
        thresholds->second.size() != tangentDim(value)) {
      throw InvalidArgument("IncrementalSmoother::update: variable " + key.toString() + " has " +
                            std::to_string(tangentDim(value)) +
                            " tangent entries, its relinearize_thresholds have " +
                            std::to_string(thresholds->second.size()));
    }
  }
  std::unordered_set<FactorId> removing;
  for (FactorId id : factors_to_remove) {
    if (id >= s.factors.size() || !s.factors[id].factor) {
      throw InvalidArgument("IncrementalSmoother::update: factor id " + std::to_string(id) +
                            " is unknown or already removed");
    }
    if (!removing.insert(id).second) {
      throw InvalidArgument("IncrementalSmoother::update: factor id " + std::to_string(id) +
                            " is listed twice for removal");
    }
  }
  for (std::size_t f = 0; f < new_factors.size(); ++f) {
    if (!new_factors[f]) {
      throw InvalidArgument("IncrementalSmoother::update: new factor " + std::to_string(f) +
                            " is null");
    }
    const Factor& factor = *new_factors[f];
    const KeyVector& keys = factor.keys();
    if (keys.empty()) throw InvalidArgument(factorName(f, factor) + " has no keys");
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (std::find(keys.begin(), keys.begin() + k, keys[k]) != keys.begin() + k) {
        throw InvalidArgument(factorName(f, factor) + " repeats a key");
      }
      if (!new_values.exists(keys[k]) && !s.position.count(keys[k])) {
        throw KeyNotFound("IncrementalSmoother::update: " + factorName(f, factor) + ": variable " +
                          keys[k].toString() +
                          " has no value (neither in the smoother nor in new_values)");
      }
    }
  }
  // A new factor's linearization (its type, shape and finiteness) is checked where it is
  // first made, in addFactor(): a failure there rolls the update back like any other.
}

void beginJournal(IncrementalSmoother::State& s) {
  Journal& j = s.journal;
  j.touched.clear();
  j.num_columns = 0;
  j.removed.clear();
  j.deltas.clear();
  j.num_nodes = s.nodes.size();
  j.next_serial = s.next_serial;
  j.num_factor_slots = s.factors.size();
  j.num_factor_positions = s.factor_positions.size();
  j.num_active_factors = s.num_active_factors;
  j.update_count = s.update_count;
  j.candidates = s.candidates;
  j.num_H_blocks = s.num_H_blocks;
  j.num_L_blocks = s.num_L_blocks;
  s.journaling = true;
}

void rollback(IncrementalSmoother::State& s) {
  Journal& j = s.journal;
  for (std::size_t t = 0; t < j.touched.size(); ++t) {
    const int p = j.touched[t];
    j.saved[t].restore(s.nodes[p]);
    s.theta.update(s.nodes[p].key, s.nodes[p].theta);
  }
  for (std::size_t t = 0; t < j.num_columns; ++t) {
    SavedColumn& saved = j.columns[t];
    VarNode& node = s.nodes[saved.position];
    node.L_diag = saved.L_diag;
    node.L_diag_inv = saved.L_diag_inv;
    node.y = saved.y;
    std::swap(node.L_rows, saved.L_rows);
    std::swap(node.L_blocks, saved.L_blocks);
  }
  for (std::size_t p = j.num_nodes; p < s.nodes.size(); ++p) {
    if (s.theta.exists(s.nodes[p].key)) s.theta.erase(s.nodes[p].key);
    s.position.erase(s.nodes[p].key);
  }
  s.nodes.resize(j.num_nodes);
  s.delta.resize(j.num_nodes);
  for (const auto& [p, delta] : j.deltas) s.delta[p] = delta;
  s.next_serial = j.next_serial;
  s.factors.resize(j.num_factor_slots);
  s.factor_positions.resize(j.num_factor_positions);
  for (const auto& [id, factor] : j.removed) s.factors[id].factor = factor;
  s.num_active_factors = j.num_active_factors;
  s.update_count = j.update_count;
  s.candidates = j.candidates;
  s.num_H_blocks = j.num_H_blocks;
  s.num_L_blocks = j.num_L_blocks;
  for (int i : s.acc_rows) {
    if (static_cast<std::size_t>(i) < s.slot_of_row.size()) s.slot_of_row[i] = -1;
  }
  s.journaling = false;
}

void addVariables(IncrementalSmoother::State& s, const Values& new_values) {
  KeyVector keys = new_values.keys();  // increasing key order: deterministic ordering
  for (Key key : keys) {
    VarNode node;
    node.key = key;
    node.serial = s.next_serial++;
    node.theta = new_values.valueAt(key);
    node.dim = tangentDim(node.theta);
    for (int e = node.dim; e < 6; ++e) node.H_diag(e, e) = 1.0;  // padding, decoupled
    const auto thresholds = s.params.relinearize_thresholds.find(key.symbol());
    node.relinearize_threshold.setConstant(s.params.relinearize_threshold);
    if (thresholds != s.params.relinearize_thresholds.end()) {
      node.relinearize_threshold.head(node.dim) = thresholds->second;
    }
    // The node first: rollback() takes out the keys of the nodes past the journal's count,
    // whichever of the maps below got them before an allocation failed.
    const Value theta = node.theta;
    s.nodes.push_back(std::move(node));
    s.delta.push_back(Vector6::Zero());
    s.position.emplace(key, static_cast<int>(s.nodes.size()) - 1);
    s.theta.insert(key, theta);
    ++s.num_L_blocks;
    ++s.num_H_blocks;
  }
  s.resizeWorkspaces();
  for (std::size_t p = s.journal.num_nodes; p < s.nodes.size(); ++p) s.addSeed(static_cast<int>(p));
}

void removeFactor(IncrementalSmoother::State& s, FactorId id) {
  s.accumulateFactor(id, -1.0);
  const FactorSlot& slot = s.factors[id];
  for (std::uint32_t a = 0; a < slot.count; ++a) {
    std::vector<FactorId>& list = s.mutableNode(s.factor_positions[slot.begin + a]).factors;
    list.erase(std::find(list.begin(), list.end(), id));
  }
  s.journal.removed.emplace_back(id, slot.factor);
  s.factors_removed_since_order = true;
  s.factors[id].factor.reset();
  --s.num_active_factors;
}

/// Whether update number `count` (from 1) relinearizes.
bool relinearizationStep(const IncrementalSmoother::State& s, std::size_t count) {
  return count % static_cast<std::size_t>(s.params.relinearize_skip) == 0;
}

/// The candidates whose delta is above the threshold, with that delta; clears the candidates.
std::vector<RelinearizationMove> takeRelinearizationMoves(IncrementalSmoother::State& s) {
  std::vector<RelinearizationMove> moves;
  moves.reserve(s.candidates.size());  // allocates before anything changes
  for (int p : s.candidates) {
    s.mutableNode(p).relinearize_candidate = false;
    if (exceedsRelinearizeThreshold(s.delta[p], s.nodes[p])) {
      moves.push_back({p, s.delta[p]});
    }
  }
  s.candidates.clear();
  return moves;
}

/// Every variable whose delta is not zero, with that delta; clears the candidates.
std::vector<RelinearizationMove> takeEveryMove(IncrementalSmoother::State& s) {
  takeRelinearizationMoves(s);
  std::vector<RelinearizationMove> moves;
  for (std::size_t p = 0; p < s.delta.size(); ++p) {
    if (!(s.delta[p].array() == 0.0).all()) moves.push_back({static_cast<int>(p), s.delta[p]});
  }
  return moves;
}

/// Moves the linearization points by `moves` and relinearizes the factors on them.
void relinearize(IncrementalSmoother::State& s, const std::vector<RelinearizationMove>& moves) {
  if (moves.empty()) return;
  std::vector<int> moved;
  for (const RelinearizationMove& move : moves) moved.push_back(move.position);
  const std::vector<FactorId> affected = s.factorsOn(moved);
  for (FactorId id : affected) s.accumulateFactor(id, -1.0);
  for (const RelinearizationMove& move : moves) {
    VarNode& node = s.mutableNode(move.position);
    node.theta = retract(node.theta, move.delta.head(node.dim));
    s.journal.deltas.emplace_back(move.position, s.delta[move.position]);
    s.delta[move.position].setZero();
    s.theta.update(node.key, node.theta);
  }
  for (FactorId id : affected) s.accumulateFactor(id, +1.0);
}

/// Whether this update's new factors go into L by rank updates (`possible`: no factor removed,
/// no variable relinearized).
bool chooseRankUpdates(IncrementalSmoother::State& s, const std::vector<FactorPtr>& new_factors,
                       bool possible) {
  using Insertion = IncrementalSmootherParams::FactorInsertion;
  switch (s.params.factor_insertion) {
    case Insertion::kRecompute:
      return false;
    case Insertion::kRankUpdate:
      return possible;
    case Insertion::kCheaper:
      return possible && s.rankUpdatesCheaper(new_factors);
  }
  return false;
}

/// Linearizes new factor number `index` of the update (factor id `id`) at theta into
/// s.linearized, checking what validateUpdate() could not without linearizing it.
void linearizeNewFactor(IncrementalSmoother::State& s, FactorId id, std::size_t index) {
  const FactorSlot& slot = s.factors[id];
  const Factor& factor = *slot.factor;
  factor.linearize(s.theta, s.linearized);  // throws TypeMismatch for a wrong variable type
  std::vector<int> tangent_dims(slot.count);
  for (std::uint32_t a = 0; a < slot.count; ++a) {
    tangent_dims[a] = s.nodes[s.factor_positions[slot.begin + a]].dim;
  }
  checkLinearizationShape(factor, tangent_dims, s.linearized);  // blocks go into 6x6 storage
  bool finite = s.linearized.residual.allFinite();
  for (const MatrixX& J : s.linearized.jacobians) finite = finite && J.allFinite();
  if (!finite) {
    throw NumericalError("IncrementalSmoother::update: " + factorName(index, factor) +
                         " has a non-finite residual or Jacobian (measurement or noise model?)");
  }
}

FactorId addFactor(IncrementalSmoother::State& s, const FactorPtr& factor, std::size_t index) {
  const FactorId id = s.factors.size();
  FactorSlot slot;
  slot.factor = factor;
  slot.begin = static_cast<std::uint32_t>(s.factor_positions.size());
  slot.count = static_cast<std::uint32_t>(factor->keys().size());
  for (Key key : factor->keys()) {
    const int p = s.position.at(key);
    s.factor_positions.push_back(p);
    s.mutableNode(p).factors.push_back(id);
  }
  s.factors.push_back(slot);
  ++s.num_active_factors;
  const std::size_t seeds_before = s.seeds.size();
  linearizeNewFactor(s, id, index);
  s.accumulateLinearized(id, +1.0);
  if (s.rank_mode && s.rankUpdate(s.factor_positions.data() + slot.begin, slot.count)) {
    // The columns of pre-existing variables are up to date: refactor() need not see them.
    const auto first_new = static_cast<int>(s.journal.num_nodes);
    auto kept = s.seeds.begin() + static_cast<std::ptrdiff_t>(seeds_before);
    for (auto it = kept; it != s.seeds.end(); ++it) {
      if (*it < first_new) {
        s.seed_stamp[*it] = 0;
      } else {
        *kept++ = *it;
      }
    }
    s.seeds.erase(kept, s.seeds.end());
  }
  return id;
}

/// update() and relinearizeAll(): `relinearize_all` moves every variable, not only those past
/// their threshold at a relinearization step.
UpdateResult runUpdate(IncrementalSmoother::State& s, const std::vector<FactorPtr>& new_factors,
                       const Values& new_values, const std::vector<FactorId>& factors_to_remove,
                       bool relinearize_all) {
  const auto t0 = std::chrono::steady_clock::now();
  validateUpdate(s, new_factors, new_values, factors_to_remove);
  UpdateResult result;
  std::vector<int> moved;  // positions whose linearization point moved, before any reorder
  std::vector<int> changed;
  ++s.stamp;
  s.seeds.clear();
  s.rank_updated_columns = 0;
  beginJournal(s);
  try {
    addVariables(s, new_values);
    for (FactorId id : factors_to_remove) removeFactor(s, id);
    if (relinearizationStep(s, ++s.update_count) || relinearize_all) {
      const std::vector<RelinearizationMove> moves =
          relinearize_all ? takeEveryMove(s) : takeRelinearizationMoves(s);
      relinearize(s, moves);
      for (const RelinearizationMove& move : moves) moved.push_back(move.position);
    }
    s.rank_mode = chooseRankUpdates(s, new_factors, factors_to_remove.empty() && moved.empty());
    for (std::size_t f = 0; f < new_factors.size(); ++f) {
      result.new_factor_ids.push_back(addFactor(s, new_factors[f], f));
    }
    s.refactor();
    // The changed columns: every pre-existing one rewritten (journaled) and every new one.
    for (std::size_t t = 0; t < s.journal.num_columns; ++t) {
      changed.push_back(s.journal.columns[t].position);
    }
    for (std::size_t p = s.journal.num_nodes; p < s.nodes.size(); ++p) {
      changed.push_back(static_cast<int>(p));
    }
    // Past the undo log nothing may throw, not even std::bad_alloc: the update is made then.
    // Back-substitution pushes each position at most once onto each of these.
    for (std::vector<int>* buffer : {&s.heap, &s.candidates}) {
      if (buffer->capacity() < s.nodes.size()) {  // geometric, like push_back's growth
        buffer->reserve(std::max(s.nodes.size(), 2 * buffer->capacity()));
      }
    }
  } catch (...) {
    rollback(s);
    throw;
  }
  s.journaling = false;
  result.variables_reeliminated = changed.size();
  result.variables_rank_updated = s.rank_updated_columns;
  s.backSubstitute(changed, false);
  if (s.fill_at_last_order == 0 && s.num_H_blocks > 0) s.fill_at_last_order = s.fill();
  // A due reorder waits for the update before a relinearization step and makes that step's
  // moves itself: it rebuilds every column anyway, and the moves would recompute their paths.
  const std::size_t next = s.update_count + 1;
  std::vector<RelinearizationMove> moves;
  bool reorder = false;
  if (s.reorderDue() && relinearizationStep(s, next)) {
    try {
      moves = takeRelinearizationMoves(s);
      reorder = true;
    } catch (const std::bad_alloc&) {  // nothing taken: the reorder waits for the next step
    }
  }
  if (reorder) {
    try {
      result.reordered = s.reorder(moves);  // false, state unchanged, on any failure inside
    } catch (const std::bad_alloc&) {       // in its preparation, before it changes anything
      result.reordered = false;
    }
    if (result.reordered) {
      result.variables_reeliminated = s.nodes.size();
      // With a step in this update too, a variable may have moved twice: counted once.
      try {
        for (const RelinearizationMove& move : moves) moved.push_back(move.position);
      } catch (const std::bad_alloc&) {  // only the count of variables_relinearized is short
      }
      std::sort(moved.begin(), moved.end());
      moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
    } else {
      for (const RelinearizationMove& move : moves) {  // left to the step itself
        s.nodes[move.position].relinearize_candidate = true;
        s.candidates.push_back(move.position);
      }
      // Not tried again before the fill has grown as much once more: each try rebuilds the
      // whole factor.
      s.fill_at_last_order = s.fill();
    }
  }
  result.variables_relinearized = moved.size();
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace

UpdateResult IncrementalSmoother::update(const std::vector<FactorPtr>& new_factors,
                                         const Values& new_values,
                                         const std::vector<FactorId>& factors_to_remove) {
  return runUpdate(*state_, new_factors, new_values, factors_to_remove, false);
}

UpdateResult IncrementalSmoother::relinearizeAll() { return runUpdate(*state_, {}, {}, {}, true); }

}  // namespace lcl::backend
