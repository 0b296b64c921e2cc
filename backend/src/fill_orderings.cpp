#include "fill_orderings.hpp"

#include <ccolamd.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "cholmod_handles.hpp"

namespace lcl::backend::ordering {

std::vector<int> minimumDegree(BlockPattern pattern) {
  const int n = static_cast<int>(pattern.constraint.size());
  if (pattern.rows.empty()) pattern.rows.push_back(0);  // CSYMAMD rejects a null row array
  std::vector<int> perm(n + 1);
  int stats[CCOLAMD_STATS];
  if (!csymamd(n, pattern.rows.data(), pattern.column_start.data(), perm.data(), nullptr, stats,
               &std::calloc, &std::free, pattern.constraint.data(), 0)) {
    return {};
  }
  perm.resize(n);
  return perm;
}

std::vector<int> nestedDissection(const BlockPattern& pattern) {
  const int n = static_cast<int>(pattern.constraint.size());
  internal::CholmodCommon common;
  // Symmetric, upper triangle used (stype 1): the entries below the diagonal are ignored, so
  // the two-triangle pattern serves as it is.
  internal::CholmodSparse matrix(
      cholmod_allocate_sparse(n, n, pattern.rows.size(), /*sorted=*/0, /*packed=*/1,
                              /*stype=*/1, CHOLMOD_PATTERN, common.get()),
      {common.get()});
  if (!matrix) return {};
  std::copy(pattern.column_start.begin(), pattern.column_start.end(), static_cast<int*>(matrix->p));
  std::copy(pattern.rows.begin(), pattern.rows.end(), static_cast<int*>(matrix->i));
  std::vector<int> perm(n, -1);
  if (!cholmod_metis(matrix.get(), nullptr, 0, /*postorder=*/1, perm.data(), common.get())) {
    return {};
  }
  // CHOLMOD does not check METIS_NodeND's own return code: make sure this is a permutation.
  std::vector<char> seen(n, 0);
  for (int j : perm) {
    if (j < 0 || j >= n || seen[j]) return {};
    seen[j] = 1;
  }
  std::stable_partition(perm.begin(), perm.end(),
                        [&](int j) { return pattern.constraint[j] == 0; });
  return perm;
}

std::vector<double> pathBlocks(const BlockPattern& pattern, const std::vector<int>& perm) {
  const int n = static_cast<int>(perm.size());
  std::vector<int> position(n);
  for (int p = 0; p < n; ++p) position[perm[p]] = p;
  // structure[p]: the rows below the diagonal of column p of L, from those of the pattern and
  // of the children's columns; a child's list is released once merged into its parent's.
  std::vector<std::vector<int>> structure(n);
  for (int j = 0; j < n; ++j) {
    for (int q = pattern.column_start[j]; q < pattern.column_start[j + 1]; ++q) {
      const int i = position[pattern.rows[q]];
      if (i > position[j]) structure[position[j]].push_back(i);
    }
  }
  std::vector<std::vector<int>> children(n);
  std::vector<int> parent(n, -1), mark(n, -1), blocks(n);
  for (int p = 0; p < n; ++p) {
    std::vector<int> rows;
    const auto add = [&](int i) {
      if (i != p && mark[i] != p) {
        mark[i] = p;
        rows.push_back(i);
      }
    };
    for (int i : structure[p]) add(i);
    for (int child : children[p]) {
      for (int i : structure[child]) add(i);
      std::vector<int>().swap(structure[child]);
    }
    blocks[p] = static_cast<int>(rows.size()) + 1;
    if (!rows.empty()) {
      parent[p] = *std::min_element(rows.begin(), rows.end());
      children[parent[p]].push_back(p);
    }
    structure[p] = std::move(rows);
  }
  std::vector<double> path_at_position(n);
  for (int p = n - 1; p >= 0; --p) {
    path_at_position[p] = blocks[p] + (parent[p] >= 0 ? path_at_position[parent[p]] : 0.0);
  }
  std::vector<double> path(n);
  for (int j = 0; j < n; ++j) path[j] = path_at_position[position[j]];
  return path;
}

}  // namespace lcl::backend::ordering
