#include "lcl/backend/chordal_initialization.hpp"

#include <Eigen/SparseCholesky>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/factors/between_factor.hpp"

namespace lcl::backend {
namespace {

/// An edge of the pose graph: indices into the solved poses (-1 = the anchor).
struct Edge {
  const BetweenFactor* factor;
  int i;
  int j;
};

/// Accumulates `min sum_e ||A_i x_i + A_j x_j + c||^2_W` over 3-vector unknowns x (k right-hand
/// sides at once), the anchor's term folded into c, and solves the normal equations.
class BlockLeastSquares {
 public:
  BlockLeastSquares(int num_unknowns, int num_rhs)
      : n_(num_unknowns), b_(MatrixX::Zero(3 * num_unknowns, num_rhs)) {}

  void add(int i, const Matrix3& A_i, int j, const Matrix3& A_j, const MatrixX& c,
           const Matrix3& W) {
    const int index[2] = {i, j};
    const Matrix3* A[2] = {&A_i, &A_j};
    for (int a = 0; a < 2; ++a) {
      if (index[a] < 0) continue;
      const Matrix3 AtW = A[a]->transpose() * W;
      b_.middleRows<3>(3 * index[a]) -= AtW * c;
      for (int b = 0; b < 2; ++b) {
        if (index[b] < 0) continue;
        const Matrix3 block = AtW * *A[b];
        for (int r = 0; r < 3; ++r) {
          for (int col = 0; col < 3; ++col) {
            triplets_.emplace_back(3 * index[a] + r, 3 * index[b] + col, block(r, col));
          }
        }
      }
    }
  }

  MatrixX solve() const {
    Eigen::SparseMatrix<double> H(3 * n_, 3 * n_);
    H.setFromTriplets(triplets_.begin(), triplets_.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
    if (ldlt.info() != Eigen::Success) {
      throw IndeterminantSystem("chordal initialization: singular system");
    }
    return ldlt.solve(b_);
  }

 private:
  int n_;
  MatrixX b_;
  std::vector<Eigen::Triplet<double>> triplets_;
};

}  // namespace

Values initializeChordal(const FactorGraph& graph, const Values& initial, Key anchor) {
  const SE3& T_anchor = initial.at<SE3>(anchor);
  // 1. The BetweenFactor edges, and the poses they connect to the anchor (breadth first).
  std::unordered_map<Key, std::vector<const BetweenFactor*>> edges_of;
  for (const FactorPtr& factor : graph.factors()) {
    const auto* between = dynamic_cast<const BetweenFactor*>(factor.get());
    if (!between) continue;
    for (Key key : between->keys()) {
      initial.at<SE3>(key);  // throws KeyNotFound / TypeMismatch naming the key
      edges_of[key].push_back(between);
    }
  }
  std::unordered_map<Key, int> index_of;  // anchor = -1
  KeyVector poses;
  std::deque<Key> frontier{anchor};
  index_of[anchor] = -1;
  std::vector<Edge> edges;
  while (!frontier.empty()) {
    const Key key = frontier.front();
    frontier.pop_front();
    for (const BetweenFactor* between : edges_of[key]) {
      for (Key other : between->keys()) {
        if (index_of.count(other)) continue;
        index_of[other] = static_cast<int>(poses.size());
        poses.push_back(other);
        frontier.push_back(other);
      }
      if (between->keys()[0] == key) {  // each edge once, from its first key
        edges.push_back({between, index_of[key], index_of[between->keys()[1]]});
      }
    }
  }
  const int n = static_cast<int>(poses.size());
  Values result = initial;
  if (n == 0) return result;

  // 2. Rotations. Row rho of R_j - R_i R_ij, transposed: x_j - R_ij^T x_i, where x_k is row rho
  //    of R_k as a column; the three rows share one matrix, so solve with three right-hand
  //    sides. The solution block of pose k is [x^0 x^1 x^2] = R_k^T.
  const Matrix3 Rt_anchor = T_anchor.rotation().matrix().transpose();
  BlockLeastSquares rotation_system(n, 3);
  for (const Edge& edge : edges) {
    const Matrix3 R_ij = edge.factor->measured().rotation().matrix();
    const Matrix3 A_i = -R_ij.transpose();
    const Matrix3 A_j = Matrix3::Identity();
    MatrixX c = MatrixX::Zero(3, 3);
    if (edge.i < 0) c += A_i * Rt_anchor;
    if (edge.j < 0) c += A_j * Rt_anchor;
    const double w = edge.factor->noiseModel().information().topLeftCorner<3, 3>().trace() / 3.0;
    rotation_system.add(edge.i, A_i, edge.j, A_j, c, w * Matrix3::Identity());
  }
  const MatrixX Rt = rotation_system.solve();
  std::vector<Matrix3> R(n);
  for (int k = 0; k < n; ++k) {
    R[k] = SO3::fromMatrix(Rt.middleRows<3>(3 * k).transpose()).matrix();
  }
  auto rotationOf = [&](int k) { return k < 0 ? T_anchor.rotation().matrix() : R[k]; };

  // 3. Translations with the rotations fixed: t_j - t_i - R_i t_ij, weighted by the edge's
  //    translation information rotated into the world frame (the residual lives in frame j).
  BlockLeastSquares translation_system(n, 1);
  for (const Edge& edge : edges) {
    const MatrixX& info = edge.factor->noiseModel().information();
    const Matrix3 R_j = rotationOf(edge.j);
    const Matrix3 W = R_j * info.bottomRightCorner<3, 3>() * R_j.transpose();
    MatrixX c = -rotationOf(edge.i) * edge.factor->measured().translation();
    if (edge.i < 0) c -= T_anchor.translation();
    if (edge.j < 0) c += T_anchor.translation();
    translation_system.add(edge.i, -Matrix3::Identity(), edge.j, Matrix3::Identity(), c, W);
  }
  const MatrixX t = translation_system.solve();
  for (int k = 0; k < n; ++k) {
    result.update(poses[k], SE3(SO3::fromMatrix(R[k]), t.middleRows<3>(3 * k)));
  }
  return result;
}

}  // namespace lcl::backend
