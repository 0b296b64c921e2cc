// Read-only queries of IncrementalSmoother: estimates, marginal covariances, error.
#include <map>
#include <string>

#include "incremental_state.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

const VarNode& nodeOf(const IncrementalSmoother::State& s, Key key) {
  const auto it = s.position.find(key);
  if (it == s.position.end()) {
    throw KeyNotFound("IncrementalSmoother: variable " + key.toString() +
                      " is not in the smoother");
  }
  return s.nodes[it->second];
}

}  // namespace

void IncrementalSmoother::throwTypeMismatch(Key key, const Value& held, const char* wanted) {
  throw TypeMismatch("IncrementalSmoother::estimate: variable " + key.toString() + " holds a " +
                     typeName(held) + ", read as a " + wanted);
}

Values IncrementalSmoother::estimate() const {
  Values values;
  for (std::size_t p = 0; p < state_->nodes.size(); ++p) {
    const VarNode& node = state_->nodes[p];
    values.insert(node.key, retract(node.theta, state_->delta[p].head(node.dim)));
  }
  return values;
}

Value IncrementalSmoother::estimateValue(Key key) const {
  const VarNode& node = nodeOf(*state_, key);
  return retract(node.theta, state_->delta[state_->position.at(key)].head(node.dim));
}

MatrixX IncrementalSmoother::marginalCovariance(Key key) const {
  // Sigma_jj = Z^T Z with L Z = E_j; Z is nonzero only on the path from j to the root.
  const State& s = *state_;
  const VarNode& target = nodeOf(s, key);
  const int j = s.position.at(key);
  std::map<int, Matrix6> pending;
  pending.emplace(j, Matrix6::Identity());
  Matrix6 sigma = Matrix6::Zero();
  while (!pending.empty()) {
    const auto it = pending.begin();
    const VarNode& node = s.nodes[it->first];
    const Matrix6 Z = node.L_diag_inv * it->second;
    pending.erase(it);
    sigma.noalias() += Z.transpose() * Z;
    for (std::size_t q = 0; q < node.L_rows.size(); ++q) {
      auto [slot, inserted] = pending.try_emplace(node.L_rows[q], Matrix6::Zero());
      (void)inserted;
      slot->second.noalias() -= node.L_blocks[q] * Z;
    }
  }
  return sigma.topLeftCorner(target.dim, target.dim);
}

std::size_t IncrementalSmoother::numVariables() const { return state_->nodes.size(); }
std::size_t IncrementalSmoother::numFactors() const { return state_->num_active_factors; }
std::size_t IncrementalSmoother::numFactorBlocks() const { return state_->num_L_blocks; }
const IncrementalSmootherParams& IncrementalSmoother::params() const { return state_->params; }

double IncrementalSmoother::error() const {
  const Values values = estimate();
  double sum = 0;
  for (const FactorSlot& slot : state_->factors) {
    if (slot.factor) sum += slot.factor->error(values);
  }
  return sum;
}

const FactorPtr& IncrementalSmoother::factor(FactorId id) const {
  if (id >= state_->factors.size() || !state_->factors[id].factor) {
    throw InvalidArgument("IncrementalSmoother::factor: id " + std::to_string(id) +
                          " is unknown or removed");
  }
  return state_->factors[id].factor;
}

}  // namespace lcl::backend
