// The reordering's building blocks: both orderings are permutations with the constrained blocks
// last, and the symbolic path count matches a dense elimination.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "../../backend/src/fill_orderings.hpp"

namespace lcl::backend::ordering {
namespace {

/// The pattern of the undirected graph on n blocks with the given edges, `constrained` of them
/// (the last ones) in constraint set 1.
BlockPattern patternOf(int n, const std::set<std::pair<int, int>>& edges, int constrained = 0) {
  std::vector<std::vector<int>> columns(n);
  for (const auto& [i, j] : edges) {
    columns[i].push_back(j);
    columns[j].push_back(i);
  }
  BlockPattern pattern;
  pattern.column_start.push_back(0);
  for (const std::vector<int>& column : columns) {
    pattern.rows.insert(pattern.rows.end(), column.begin(), column.end());
    pattern.column_start.push_back(static_cast<int>(pattern.rows.size()));
  }
  pattern.constraint.assign(n, 0);
  std::fill(pattern.constraint.end() - constrained, pattern.constraint.end(), 1);
  return pattern;
}

std::set<std::pair<int, int>> randomEdges(int n, int count, std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::set<std::pair<int, int>> edges;
  for (int k = 1; k < n; ++k) edges.insert({k - 1, k});  // connected: a chain and chords
  while (static_cast<int>(edges.size()) < n - 1 + count) {
    const int i = pick(rng), j = pick(rng);
    if (i != j) edges.insert(std::minmax(i, j));
  }
  return edges;
}

/// pathBlocks by dense symbolic elimination in the ordering perm.
std::vector<double> densePathBlocks(int n, const std::set<std::pair<int, int>>& edges,
                                    const std::vector<int>& perm) {
  std::vector<int> position(n);
  for (int p = 0; p < n; ++p) position[perm[p]] = p;
  std::vector<std::vector<bool>> L(n, std::vector<bool>(n, false));
  for (const auto& [i, j] : edges) {
    const auto [low, high] = std::minmax(position[i], position[j]);
    L[high][low] = true;
  }
  for (int k = 0; k < n; ++k) {
    for (int i = k + 1; i < n; ++i) {
      for (int j = k + 1; j < i; ++j) {
        if (L[i][k] && L[j][k]) L[i][j] = true;
      }
    }
  }
  std::vector<double> at_position(n, 0.0);
  for (int p = n - 1; p >= 0; --p) {
    int blocks = 1, parent = -1;
    for (int i = n - 1; i > p; --i) {
      if (L[i][p]) {
        ++blocks;
        parent = i;
      }
    }
    at_position[p] = blocks + (parent >= 0 ? at_position[parent] : 0.0);
  }
  std::vector<double> path(n);
  for (int j = 0; j < n; ++j) path[j] = at_position[position[j]];
  return path;
}

void expectPermutationWithConstrainedLast(const std::vector<int>& perm,
                                          const BlockPattern& pattern) {
  const int n = static_cast<int>(pattern.constraint.size());
  ASSERT_EQ(static_cast<int>(perm.size()), n);
  std::vector<int> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
  const auto first_constrained =
      std::find_if(perm.begin(), perm.end(), [&](int j) { return pattern.constraint[j] == 1; });
  EXPECT_TRUE(std::all_of(first_constrained, perm.end(),
                          [&](int j) { return pattern.constraint[j] == 1; }));
}

TEST(FillOrderings, OnAChainTheNaturalPathCountsEveryLaterColumn) {
  const int n = 7;
  std::set<std::pair<int, int>> chain;
  for (int k = 1; k < n; ++k) chain.insert({k - 1, k});
  std::vector<int> natural(n);
  std::iota(natural.begin(), natural.end(), 0);
  const std::vector<double> path = pathBlocks(patternOf(n, chain), natural);
  // Column p holds its diagonal and row p + 1; the root only its diagonal.
  for (int p = 0; p < n; ++p) EXPECT_EQ(path[p], 2 * (n - 1 - p) + 1) << p;
}

TEST(FillOrderings, PathBlocksMatchDenseEliminationInEveryOrdering) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 12 + trial;
    const auto edges = randomEdges(n, n / 2 + trial, rng);
    const BlockPattern pattern = patternOf(n, edges, 3);
    std::vector<int> shuffled(n);
    std::iota(shuffled.begin(), shuffled.end(), 0);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (const std::vector<int>& perm :
         {shuffled, minimumDegree(pattern), nestedDissection(pattern)}) {
      ASSERT_EQ(static_cast<int>(perm.size()), n);
      EXPECT_EQ(pathBlocks(pattern, perm), densePathBlocks(n, edges, perm)) << "trial " << trial;
    }
  }
}

TEST(FillOrderings, BothOrderingsPutTheConstrainedBlocksLast) {
  std::mt19937 rng(9);
  for (int constrained : {1, 4, 10}) {
    const auto edges = randomEdges(60, 40, rng);
    const BlockPattern pattern = patternOf(60, edges, constrained);
    expectPermutationWithConstrainedLast(minimumDegree(pattern), pattern);
    expectPermutationWithConstrainedLast(nestedDissection(pattern), pattern);
  }
  // No edges at all: every ordering is a permutation.
  const BlockPattern isolated = patternOf(5, {}, 2);
  expectPermutationWithConstrainedLast(minimumDegree(isolated), isolated);
  expectPermutationWithConstrainedLast(nestedDissection(isolated), isolated);
}

TEST(FillOrderings, NestedDissectionShortensThePathsOfALongLoop) {
  // A ring of 200 blocks: minimum degree eliminates it as a chain around the ring, nested
  // dissection halves it recursively, so the mean path to the root is several times shorter.
  const int n = 200;
  std::set<std::pair<int, int>> ring;
  for (int k = 0; k < n; ++k) ring.insert(std::minmax(k, (k + 1) % n));
  const BlockPattern pattern = patternOf(n, ring);
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const double dissection = mean(pathBlocks(pattern, nestedDissection(pattern)));
  const double minimum_degree = mean(pathBlocks(pattern, minimumDegree(pattern)));
  EXPECT_LT(3 * dissection, minimum_degree) << dissection << " vs " << minimum_degree;
}

}  // namespace
}  // namespace lcl::backend::ordering
