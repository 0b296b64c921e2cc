// replayIncrementally: one IncrementalSmoother::update per vertex, in key order.
#include <algorithm>
#include <unordered_map>

#include "lcl/backend/incremental_smoother.hpp"

namespace lcl::backend {

ReplayResult replayIncrementally(const std::vector<FactorPtr>& factors, const Values& initial,
                                 const std::vector<FactorPtr>& anchor_factors,
                                 const IncrementalSmootherParams& params, int max_settle_updates,
                                 const ReplayCallback& on_vertex) {
  const KeyVector keys = initial.keys();
  std::unordered_map<Key, std::size_t> rank;
  for (std::size_t r = 0; r < keys.size(); ++r) rank.emplace(keys[r], r);
  // A factor goes in with its newest vertex; factors on unknown keys go in with the first
  // vertex, where update() rejects them by name.
  std::vector<std::vector<FactorPtr>> due(std::max<std::size_t>(keys.size(), 1));
  auto schedule = [&](const FactorPtr& factor) {
    std::size_t newest = 0;
    for (Key key : factor->keys()) {
      const auto it = rank.find(key);
      if (it == rank.end()) {
        newest = 0;
        break;
      }
      newest = std::max(newest, it->second);
    }
    due[newest].push_back(factor);
  };
  for (const FactorPtr& factor : anchor_factors) schedule(factor);
  for (const FactorPtr& factor : factors) schedule(factor);

  IncrementalSmoother smoother(params);
  ReplayResult result;
  result.update_ms.reserve(keys.size());
  Values pending;  // vertices that had no factor to an earlier one yet
  auto run = [&](const std::vector<FactorPtr>& new_factors, const Values& new_values) {
    const UpdateResult update = smoother.update(new_factors, new_values);
    result.update_ms.push_back(update.time_s * 1e3);
    result.total_time_s += update.time_s;
    if (on_vertex) on_vertex(result.update_ms.size(), keys.size());
  };
  for (std::size_t r = 0; r < keys.size(); ++r) {
    const Key key = keys[r];
    if (due[r].empty()) {
      // Without a factor the smoother cannot place it (also the first vertex, e.g. a landmark
      // keyed before the poses that see it): it goes in with the first factor on it.
      pending.insert(key, initial.valueAt(key));
      run({}, Values());
      continue;
    }
    // Newest known neighbour through one of the due factors.
    Key ref = key;
    std::size_t ref_rank = 0;
    bool has_ref = false;
    for (const FactorPtr& factor : due[r]) {
      for (Key other : factor->keys()) {
        const auto it = rank.find(other);
        if (other == key || it == rank.end() || it->second >= r || pending.exists(other)) continue;
        if (!has_ref || it->second > ref_rank) {
          ref = other;
          ref_rank = it->second;
          has_ref = true;
        }
      }
    }
    Values new_values;
    const Value& guess = initial.valueAt(key);
    if (has_ref && std::holds_alternative<SE3>(guess) &&
        std::holds_alternative<SE3>(initial.valueAt(ref))) {
      const SE3 T_ref_new = initial.at<SE3>(ref).between(std::get<SE3>(guess));
      new_values.insert(key, smoother.estimate<SE3>(ref) * T_ref_new);
    } else {
      new_values.insert(key, guess);
    }
    for (const FactorPtr& factor : due[r]) {
      for (Key other : factor->keys()) {
        if (!pending.exists(other)) continue;
        // Placed like the new vertex: the same relative pose as in `initial`.
        const Value& mine = new_values.valueAt(key);
        if (std::holds_alternative<SE3>(mine) && std::holds_alternative<SE3>(guess) &&
            std::holds_alternative<SE3>(pending.valueAt(other))) {
          new_values.insert(
              other, std::get<SE3>(mine) * std::get<SE3>(guess).between(pending.at<SE3>(other)));
        } else {
          new_values.insert(other, pending.valueAt(other));
        }
        pending.erase(other);
      }
    }
    run(due[r], new_values);
  }
  if (!pending.empty()) smoother.update({}, pending);  // never constrained: throws, naming it
  for (; result.settle_updates < max_settle_updates && !result.settled; ++result.settle_updates) {
    const Values before = smoother.estimate();
    result.total_time_s += smoother.relinearizeAll().time_s;
    const Values after = smoother.estimate();
    // Rounding moves a coordinate by about 1e-16 of its size: stopped moving means within
    // 1e-12 of the largest translation (a map 1 km across settles as one of 1 m).
    double change = 0.0, scale = 1.0;
    for (Key key : keys) {
      const VectorX step = localCoordinates(before.valueAt(key), after.valueAt(key));
      change = std::max(change, step.cwiseAbs().maxCoeff());
      if (const SE3* pose = std::get_if<SE3>(&after.valueAt(key))) {
        scale = std::max(scale, pose->translation().cwiseAbs().maxCoeff());
      }
    }
    result.settled = change < 1e-12 * scale;
  }
  result.values = smoother.estimate();
  result.final_error = smoother.error();
  return result;
}

}  // namespace lcl::backend
