#pragma once
// Small pose graphs shared by the incremental smoother tests, and the name of an ordering for
// the tests parameterized by it.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lcl/backend/factor_graph.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/prior_factor.hpp"

namespace lcl::backend::testing {

/// A noisy loop of `n` poses on a circle: odometry, a loop closure every 7 poses back to the
/// pose 5 before, a prior on x0; `initial` is chained noisy odometry.
struct TestGraph {
  std::vector<FactorPtr> factors;  // odometry and loops
  std::vector<FactorPtr> anchors;  // the prior on x0
  Values initial;
  std::vector<FactorPtr> anchorsThenFactors() const {
    std::vector<FactorPtr> out = anchors;
    out.insert(out.end(), factors.begin(), factors.end());
    return out;
  }
  FactorGraph all() const {
    FactorGraph graph;
    for (const auto& f : anchors) graph.add(f);
    for (const auto& f : factors) graph.add(f);
    return graph;
  }
};

inline SE3 circlePose(int i, int n) {
  const double angle = 2.0 * 3.14159265358979 * i / n;
  return SE3(SO3::Exp(Vector3(0.1 * std::sin(angle), 0.05, angle)),
             Vector3(5 * std::cos(angle), 5 * std::sin(angle), 0.3 * std::sin(2 * angle)));
}

inline TestGraph makeLoopGraph(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto perturb = [&](double sigma_r, double sigma_t) {
    Vector6 xi;
    for (int e = 0; e < 6; ++e) xi[e] = noise(rng) * (e < 3 ? sigma_r : sigma_t);
    return SE3::Exp(xi);
  };
  const NoiseModel odo =
      NoiseModel::Diagonal((Vector6() << 0.02, 0.02, 0.02, 0.1, 0.1, 0.1).finished());
  TestGraph g;
  g.anchors.push_back(
      std::make_shared<PriorFactor>(Key(0), circlePose(0, n), NoiseModel::Isotropic(6, 1e-3)));
  SE3 chained = circlePose(0, n);
  g.initial.insert(Key(0), chained);
  for (int i = 1; i < n; ++i) {
    const SE3 meas = circlePose(i - 1, n).between(circlePose(i, n)) * perturb(0.02, 0.1);
    g.factors.push_back(std::make_shared<BetweenFactor>(Key(i - 1), Key(i), meas, odo));
    chained = chained * meas;
    g.initial.insert(Key(i), chained);
    if (i % 7 == 0 && i >= 5) {
      const SE3 loop = circlePose(i - 5, n).between(circlePose(i, n)) * perturb(0.02, 0.1);
      g.factors.push_back(std::make_shared<BetweenFactor>(Key(i - 5), Key(i), loop, odo));
    }
  }
  const SE3 close = circlePose(n - 1, n).between(circlePose(0, n)) * perturb(0.02, 0.1);
  g.factors.push_back(std::make_shared<BetweenFactor>(Key(n - 1), Key(0), close, odo));
  return g;
}

/// A `rows` x `cols` grid of poses visited row by row: odometry between consecutive poses and
/// a factor to the pose one row back, so the separators are about `cols` poses wide (like
/// sphere2500's rings); a prior on x0; `initial` is chained noisy odometry.
inline TestGraph makeGridGraph(int rows, int cols, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto truth = [cols](int i) {
    return SE3(SO3::Exp(Vector3(0, 0, 0.05 * (i % cols))),
               Vector3(i % cols, i / cols, 0.1 * std::sin(0.3 * i)));
  };
  auto measured = [&](int a, int b) {
    Vector6 xi;
    for (int e = 0; e < 6; ++e) xi[e] = noise(rng) * (e < 3 ? 0.01 : 0.05);
    return truth(a).between(truth(b)) * SE3::Exp(xi);
  };
  const NoiseModel sigma =
      NoiseModel::Diagonal((Vector6() << 0.01, 0.01, 0.01, 0.05, 0.05, 0.05).finished());
  TestGraph g;
  g.anchors.push_back(
      std::make_shared<PriorFactor>(Key(0), truth(0), NoiseModel::Isotropic(6, 1e-3)));
  g.initial.insert(Key(0), truth(0));
  for (int i = 1; i < rows * cols; ++i) {
    const SE3 odometry = measured(i - 1, i);
    g.factors.push_back(std::make_shared<BetweenFactor>(Key(i - 1), Key(i), odometry, sigma));
    g.initial.insert(Key(i), g.initial.at<SE3>(Key(i - 1)) * odometry);
    if (i >= cols) {
      g.factors.push_back(
          std::make_shared<BetweenFactor>(Key(i - cols), Key(i), measured(i - cols, i), sigma));
    }
  }
  return g;
}

/// The replay update of vertex `i` of `g`: the factors whose newest key is `i` (after the
/// anchors, for x0) and the initial value of x_i.
struct VertexUpdate {
  std::vector<FactorPtr> factors;
  Values values;
};
inline VertexUpdate vertexUpdate(const TestGraph& g, int i) {
  VertexUpdate update;
  if (i == 0) update.factors = g.anchors;
  for (const FactorPtr& f : g.factors) {
    int newest = 0;
    for (Key key : f->keys()) newest = std::max(newest, static_cast<int>(key.index()));
    if (newest == i) update.factors.push_back(f);
  }
  update.values.insert(Key(i), g.initial.at<SE3>(Key(i)));
  return update;
}

/// The reordering's name, for INSTANTIATE_TEST_SUITE_P.
inline std::string orderingName(
    const ::testing::TestParamInfo<IncrementalSmootherParams::Reordering>& info) {
  switch (info.param) {
    case IncrementalSmootherParams::Reordering::kCheaperConstrained:
      return "Cheaper";
    case IncrementalSmootherParams::Reordering::kConstrainedColamd:
      return "Colamd";
    case IncrementalSmootherParams::Reordering::kConstrainedMetis:
      return "Metis";
    case IncrementalSmootherParams::Reordering::kNatural:
      return "Natural";
  }
  return "Unknown";
}

/// Largest tangent distance between the poses of two Values over the same keys.
inline double maxPoseDifference(const Values& a, const Values& b) {
  double worst = 0;
  for (Key key : a.keys()) {
    worst = std::max(worst, a.at<SE3>(key).localCoordinates(b.at<SE3>(key)).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace lcl::backend::testing
