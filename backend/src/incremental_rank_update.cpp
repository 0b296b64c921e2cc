// Adding one factor to the block Cholesky factor of IncrementalSmoother without recomputing
// columns: L' L'^T = L L^T + W W^T with W = J^T (the factor's whitened Jacobian, one 6x6 block
// per variable, the residual padded to 6 columns), column by column up the elimination tree
// with one orthogonal transform per column; y = L^-1 b rides along as the augmented row.
// Derivation in docs/math/incremental_smoother.md ("Rank updates").
#include <algorithm>
#include <numeric>

#include "block_kernels.hpp"
#include "incremental_state.hpp"

namespace lcl::backend {
namespace {

using kernels::Matrix12;
using RowVector12 = Eigen::Matrix<double, 1, 12>;

}  // namespace

bool IncrementalSmoother::State::rankUpdatesCheaper(const std::vector<FactorPtr>& new_factors) {
  // Block products: a rank update costs about 4 per block of each column on a factor's path
  // (one 6x12 by 12x12 product), per factor; recomputing a column costs one per block of its
  // descendants' columns at and below its row, once for the union of the paths. Those rows are
  // among the column's own (the elimination tree's row-subset property); half of them is
  // counted, which keeps this estimate at one step per column.
  const int first_new = static_cast<int>(journal.num_nodes);
  double rank_cost = 0;
  double recompute_cost = 0;
  for (const FactorPtr& factor : new_factors) {
    int j = first_new;
    for (Key key : factor->keys()) j = std::min(j, position.at(key));
    while (j < first_new) {
      const VarNode& nj = nodes[j];
      rank_cost += 4.0 * static_cast<double>(nj.L_rows.size() + 2);
      if (plan_stamp[j] != stamp) {
        plan_stamp[j] = stamp;
        const auto rows = static_cast<double>(nj.L_rows.size());
        recompute_cost += rows + 0.5 * static_cast<double>(nj.row_struct.size()) * (rows + 1);
      }
      if (nj.L_rows.empty()) break;
      j = nj.L_rows.front();
    }
  }
  return rank_cost < recompute_cost;
}

bool IncrementalSmoother::State::rankUpdate(const int* pos, std::uint32_t count) {
  const LinearizedFactor& lin = linearized;
  const int k = static_cast<int>(lin.residual.size());
  if (k > 6) return false;
  const int first_new = static_cast<int>(journal.num_nodes);

  // W and the augmented row -r^T, rows sorted by position.
  w_order.resize(count);
  std::iota(w_order.begin(), w_order.end(), 0);
  std::sort(w_order.begin(), w_order.end(), [pos](int a, int c) { return pos[a] < pos[c]; });
  w_rows.clear();
  w_blocks.clear();
  for (int a : w_order) {
    const MatrixX& J = lin.jacobians[a];
    w_rows.push_back(pos[a]);
    w_blocks.emplace_back(Matrix6::Zero());
    w_blocks.back().topLeftCorner(J.cols(), k) = J.transpose();
  }
  Eigen::Matrix<double, 1, 6> w_y = Eigen::Matrix<double, 1, 6>::Zero();
  w_y.head(k) = -lin.residual.transpose();

  Matrix6 L_new;
  Matrix12 Q;
  // The rows of W: the factor's variables, then those of the column last rewritten.
  const std::vector<int>* rows_of_W = &w_rows;
  while (!rows_of_W->empty() && rows_of_W->front() < first_new) {
    const std::vector<int>& W_rows = *rows_of_W;
    const int j = W_rows.front();
    const VarNode& nj = nodes[j];
    kernels::columnTransform(nj.L_diag, w_blocks.front(), L_new, Q);
    // Rows of the new column: the old ones merged with those of W below j (fill).
    merged_rows.clear();
    merged_L.clear();
    merged_W.clear();
    std::size_t a = 0;
    std::size_t c = 1;
    while (a < nj.L_rows.size() || c < W_rows.size()) {
      const bool from_L = c == W_rows.size() || (a < nj.L_rows.size() && nj.L_rows[a] <= W_rows[c]);
      const bool from_W = a == nj.L_rows.size() || (c < W_rows.size() && W_rows[c] <= nj.L_rows[a]);
      const int i = from_L ? nj.L_rows[a] : W_rows[c];
      if (!from_L) {
        mutableNode(i).row_struct.push_back(j);
        ++num_L_blocks;
      }
      merged_rows.push_back(i);
      merged_L.emplace_back();
      merged_W.emplace_back();
      kernels::rotatePair(from_L ? &nj.L_blocks[a++] : nullptr, from_W ? &w_blocks[c++] : nullptr,
                          Q, merged_L.back(), merged_W.back());
    }
    RowVector12 augmented;
    augmented << nj.y.transpose(), w_y;
    augmented = augmented * Q;
    w_y = augmented.tail<6>();
    installColumn(j, L_new, kernels::lowerTriangularInverse(L_new), augmented.head<6>().transpose(),
                  merged_rows, merged_L);
    std::swap(w_blocks, merged_W);
    rows_of_W = &nodes[j].L_rows;
    ++rank_updated_columns;
  }
  return true;
}

}  // namespace lcl::backend
