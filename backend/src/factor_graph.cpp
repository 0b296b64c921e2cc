#include "lcl/backend/factor_graph.hpp"

#include <algorithm>

#include "lcl/core/exceptions.hpp"

namespace lcl::backend {

void FactorGraph::add(FactorPtr factor) {
  if (!factor) throw InvalidArgument("FactorGraph::add: null factor");
  factors_.push_back(std::move(factor));
}

double FactorGraph::error(const Values& values) const {
  double total = 0.0;
  for (const FactorPtr& factor : factors_) total += factor->error(values);
  return total;
}

KeyVector FactorGraph::keys() const {
  KeyVector keys;
  for (const FactorPtr& factor : factors_) {
    keys.insert(keys.end(), factor->keys().begin(), factor->keys().end());
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

}  // namespace lcl::backend
