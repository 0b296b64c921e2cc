#pragma once
// The solvers the shared parameterized test runs: the batch solvers, Ceres and the incremental
// smoother (fed one vertex at a time, then updated without new factors until it stops moving).

#include <algorithm>
#include <chrono>
#include <string>
#include <unordered_map>
#include <vector>

#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/gauss_newton.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"

namespace lcl::backend::test {

enum class SolverKind { kGaussNewton, kLevenbergMarquardt, kCeres, kIncremental };

inline std::string nameOf(SolverKind kind) {
  switch (kind) {
    case SolverKind::kGaussNewton:
      return "GaussNewton";
    case SolverKind::kLevenbergMarquardt:
      return "LevenbergMarquardt";
    case SolverKind::kCeres:
      return "Ceres";
    case SolverKind::kIncremental:
      return "IncrementalSmoother";
  }
  return "Unknown";
}

/// The smoother fed as a replay (vertices in key order, each with the factors whose keys are
/// all known by then; a factor on a key without a value goes in with the first vertex, where
/// update() rejects it), then empty updates until the estimate moves by less than 1e-12.
inline OptimizationResult solveIncrementally(const FactorGraph& graph, const Values& initial) {
  const auto start = std::chrono::steady_clock::now();
  IncrementalSmootherParams params;
  params.relinearize_threshold = 1e-9;
  params.wildfire_threshold = 0.0;
  const KeyVector keys = initial.keys();
  std::unordered_map<Key, std::size_t> rank;
  for (std::size_t r = 0; r < keys.size(); ++r) rank.emplace(keys[r], r);
  std::vector<std::vector<FactorPtr>> due(std::max<std::size_t>(keys.size(), 1));
  for (const FactorPtr& factor : graph.factors()) {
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
  }
  IncrementalSmoother smoother(params);
  OptimizationResult result{initial, {}};
  result.summary.initial_error = graph.error(initial);
  for (std::size_t r = 0; r < keys.size(); ++r) {
    Values value;
    value.insert(keys[r], initial.valueAt(keys[r]));
    smoother.update(due[r], value);
    ++result.summary.iterations;
  }
  result.summary.termination = Termination::kMaxIterations;
  for (int extra = 0; extra < 50; ++extra) {
    const Values before = smoother.estimate();
    smoother.update({}, {});
    ++result.summary.iterations;
    double change = 0.0;
    for (Key key : keys) {
      change = std::max(
          change,
          before.at<SE3>(key).localCoordinates(smoother.estimate<SE3>(key)).cwiseAbs().maxCoeff());
    }
    if (change < 1e-12) {
      result.summary.termination = Termination::kConverged;
      break;
    }
  }
  result.values = smoother.estimate();
  result.summary.final_error = graph.error(result.values);
  result.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

/// Runs `kind` to a tight optimum.
inline OptimizationResult solve(SolverKind kind, const FactorGraph& graph, const Values& initial) {
  switch (kind) {
    case SolverKind::kGaussNewton: {
      GaussNewtonParams params;
      params.relative_error_tol = 1e-12;
      params.absolute_error_tol = 1e-12;
      return optimizeGaussNewton(graph, initial, params);
    }
    case SolverKind::kLevenbergMarquardt: {
      LevenbergMarquardtParams params;
      params.relative_error_tol = 1e-12;
      params.absolute_error_tol = 1e-12;
      return optimizeLevenbergMarquardt(graph, initial, params);
    }
    case SolverKind::kCeres: {
      CeresParams params;
      params.function_tolerance = 1e-14;
      params.gradient_tolerance = 1e-14;
      params.parameter_tolerance = 1e-12;
      return optimizeCeres(graph, initial, params);
    }
    case SolverKind::kIncremental:
      return solveIncrementally(graph, initial);
  }
  throw InvalidArgument("unknown solver kind");
}

}  // namespace lcl::backend::test
