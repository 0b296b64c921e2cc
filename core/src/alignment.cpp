#include "lcl/core/alignment.hpp"

#include <Eigen/SVD>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl {

namespace {

/// Kabsch with weights; `R_b_a_sum`, given, is sum_k R_b[k] R_a[k]^T of the orientations, added
/// to the cross-covariance where the positions' leaves a direction undetermined.
SE3 kabsch(const std::vector<Vector3>& p_a, const std::vector<Vector3>& p_b,
           const std::vector<double>* weights, const Matrix3* R_b_a_sum) {
  const std::size_t n = p_a.size();
  if (n != p_b.size()) {
    throw InvalidArgument("alignRigid: " + std::to_string(n) + " points against " +
                          std::to_string(p_b.size()));
  }
  if (n < 3) throw InvalidArgument("alignRigid: needs at least 3 points, got " + std::to_string(n));
  if (weights && weights->size() != n) {
    throw InvalidArgument("alignRigid: " + std::to_string(weights->size()) + " weights for " +
                          std::to_string(n) + " points");
  }
  const auto weight = [&](std::size_t k) { return weights ? (*weights)[k] : 1.0; };

  double total = 0.0;
  Vector3 mean_a = Vector3::Zero(), mean_b = Vector3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double w = weight(k);
    if (!(w >= 0.0)) throw InvalidArgument("alignRigid: weight " + std::to_string(k) + " < 0");
    total += w;
    mean_a += w * p_a[k];
    mean_b += w * p_b[k];
  }
  if (!(total > 0.0)) throw InvalidArgument("alignRigid: all weights are zero");
  mean_a /= total;
  mean_b /= total;
  if (!mean_a.allFinite() || !mean_b.allFinite()) {
    throw NumericalError("alignRigid: points are not finite");
  }

  // Cross-covariance H = sum w (b - mean_b)(a - mean_a)^T; R = V diag(1, 1, det) U^T.
  Matrix3 H = Matrix3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    H += weight(k) * (p_b[k] - mean_b) * (p_a[k] - mean_a).transpose();
  }
  if (R_b_a_sum) {
    // The orientations as a tie-breaker, weighted 1e-6 of the positions' spread: they decide
    // the directions the positions leave free or nearly so (a straight drive's roll, a robot
    // standing still) and turn the well-determined ones by about 1e-6 rad at most.
    const double spread = H.norm();
    H += (spread > 0.0 ? 1e-6 * spread / static_cast<double>(n) : 1.0) * *R_b_a_sum;
  }
  const Eigen::JacobiSVD<Matrix3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 D = Matrix3::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Matrix3 R_a_b = svd.matrixV() * D * svd.matrixU().transpose();
  return SE3(SO3::fromMatrix(R_a_b), mean_a - R_a_b * mean_b);
}

}  // namespace

SE3 alignRigid(const std::vector<Vector3>& p_a, const std::vector<Vector3>& p_b,
               const std::vector<double>* weights) {
  return kabsch(p_a, p_b, weights, nullptr);
}

SE3 alignRigid(const std::vector<SE3>& T_a, const std::vector<SE3>& T_b) {
  if (T_a.size() != T_b.size()) {
    throw InvalidArgument("alignRigid: " + std::to_string(T_a.size()) + " poses against " +
                          std::to_string(T_b.size()));
  }
  std::vector<Vector3> p_a, p_b;
  Matrix3 R_b_a_sum = Matrix3::Zero();
  for (std::size_t k = 0; k < T_a.size(); ++k) {
    p_a.push_back(T_a[k].translation());
    p_b.push_back(T_b[k].translation());
    R_b_a_sum += T_b[k].rotation().matrix() * T_a[k].rotation().matrix().transpose();
  }
  return kabsch(p_a, p_b, nullptr, &R_b_a_sum);
}

}  // namespace lcl
