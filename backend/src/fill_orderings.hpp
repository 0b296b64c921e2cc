#pragma once
// Fill-reducing orderings of a block pattern for IncrementalSmoother's reordering, and the
// symbolic cost that chooses between them. Private to the backend (tests include it directly).

#include <vector>

namespace lcl::backend::ordering {

/// A symmetric block pattern in compressed columns, both triangles, diagonal omitted, and a
/// constraint set per block: those with constraint 1 are ordered after those with 0.
struct BlockPattern {
  std::vector<int> column_start;  // size n + 1
  std::vector<int> rows;
  std::vector<int> constraint;  // size n, each 0 or 1
};

/// Constrained minimum degree (SuiteSparse CSYMAMD): the new-to-old permutation, or empty if
/// it failed.
std::vector<int> minimumDegree(BlockPattern pattern);

/// METIS nested dissection (through CHOLMOD, postordered), then the constrained blocks moved
/// last keeping their order: the new-to-old permutation, or empty if it failed.
std::vector<int> nestedDissection(const BlockPattern& pattern);

/// For each block (by its index in `pattern`), the number of nonzero blocks of the Cholesky
/// factor on the elimination-tree path from its column to the root, diagonal blocks included,
/// in the ordering `perm` (new-to-old): about a quarter of the block products of a rank update
/// that starts there. A symbolic factorization, O(nnz(L)).
std::vector<double> pathBlocks(const BlockPattern& pattern, const std::vector<int>& perm);

}  // namespace lcl::backend::ordering
