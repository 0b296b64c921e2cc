#include "lcl/backend/factor_graph.hpp"

#include <algorithm>
#include <iterator>

#include "lcl/core/exceptions.hpp"

namespace lcl::backend {

void FactorGraph::add(FactorPtr factor) {
  if (!factor) throw InvalidArgument("FactorGraph::add: null factor");
  factors_.push_back(std::move(factor));
}

void FactorGraph::addAll(std::vector<FactorPtr> factors) {  // by value: may be factors_ itself
  for (std::size_t k = 0; k < factors.size(); ++k) {
    if (!factors[k]) {
      throw InvalidArgument("FactorGraph::add: factor " + std::to_string(k) + " of " +
                            std::to_string(factors.size()) + " is null");
    }
  }
  factors_.insert(factors_.end(), std::make_move_iterator(factors.begin()),
                  std::make_move_iterator(factors.end()));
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
