#pragma once
/// @file factor_graph.hpp
/// A nonlinear factor graph: an ordered list of shared, immutable factors. Its objective at a
/// set of values is the sum of the factor errors, `sum_f error_f(values)`, the same quantity as
/// GTSAM's `NonlinearFactorGraph::error` (0.5 * squared whitened norm per Gaussian factor).

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "lcl/core/factor.hpp"

namespace lcl::backend {

class FactorGraph {
 public:
  FactorGraph() = default;

  /// Appends `factor`; throws InvalidArgument if it is null.
  void add(FactorPtr factor);
  /// Appends each of `factors` in order (e.g. io::makeBetweenFactors' result, or another
  /// graph's factors()); throws InvalidArgument, adding none, if one is null.
  void addAll(std::vector<FactorPtr> factors);
  /// Appends `std::make_shared<F>(args...)`.
  template <class F, class... Args>
  void emplace(Args&&... args) {
    add(std::make_shared<F>(std::forward<Args>(args)...));
  }

  std::size_t size() const { return factors_.size(); }
  bool empty() const { return factors_.empty(); }
  const std::vector<FactorPtr>& factors() const { return factors_; }
  /// The i-th factor in insertion order; `i < size()` (unchecked, as std::vector).
  const FactorPtr& operator[](std::size_t i) const { return factors_[i]; }

  /// Sum of the factor errors at `values`; throws KeyNotFound / TypeMismatch from the factors.
  double error(const Values& values) const;
  /// Every key some factor touches, sorted and unique.
  KeyVector keys() const;

 private:
  std::vector<FactorPtr> factors_;
};

}  // namespace lcl::backend
