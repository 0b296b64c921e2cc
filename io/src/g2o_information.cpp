// The g2o <-> lcl information permutation, the repair of indefinite information matrices and
// the conversion of edges to factors.
#include <Eigen/Eigenvalues>
#include <sstream>

#include "lcl/core/exceptions.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/io/g2o.hpp"

namespace lcl::io {
namespace {

// g2o's tangent is [t; r], lcl's is [r; t]: entry k of one is entry (k + 3) % 6 of the other.
// This is the only place the permutation is written.
Matrix6 swapTangentBlocks(const Matrix6& A) {
  Eigen::PermutationMatrix<6> P;
  P.indices() << 3, 4, 5, 0, 1, 2;
  return P * A * P.transpose();
}

}  // namespace

Matrix6 informationFromG2o(const Matrix6& information_g2o) {
  return swapTangentBlocks(information_g2o);
}

Matrix6 informationToG2o(const Matrix6& information_lcl) {
  return swapTangentBlocks(information_lcl);
}

void G2oReadOptions::validate() const {
  if (!(repair_relative_floor > 0.0 && repair_relative_floor < 1.0)) {
    throw InvalidArgument("G2oReadOptions::repair_relative_floor must be in (0, 1), got " +
                          std::to_string(repair_relative_floor));
  }
}

bool repairInformation(Matrix6& information, double relative_floor) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(information);
  if (eigen.info() != Eigen::Success) {
    throw NumericalError("repairInformation: eigen decomposition failed");
  }
  Vector6 lambda = eigen.eigenvalues();  // increasing
  const double lambda_max = lambda[5];
  if (!(lambda_max > 0.0)) {
    throw NumericalError("information has no positive eigenvalue (largest " +
                         numberForMessage(lambda_max) + "), cannot repair");
  }
  const double floor = relative_floor * lambda_max;
  if (lambda[0] >= floor) return false;
  lambda = lambda.cwiseMax(floor);
  const Matrix6 repaired =
      eigen.eigenvectors() * lambda.asDiagonal() * eigen.eigenvectors().transpose();
  information = 0.5 * (repaired + repaired.transpose());
  return true;
}

std::vector<FactorPtr> makeBetweenFactors(const std::vector<G2oEdge>& edges) {
  std::vector<FactorPtr> factors;
  factors.reserve(edges.size());
  for (const G2oEdge& edge : edges) {
    try {
      factors.push_back(std::make_shared<BetweenFactor>(
          edge.from, edge.to, edge.T_from_to, NoiseModel::FromInformation(edge.information)));
    } catch (const NumericalError& e) {
      std::ostringstream msg;
      msg << "edge " << edge.from << " -> " << edge.to;
      if (edge.line > 0) msg << " (line " << edge.line << ")";
      msg << ": " << e.what();
      throw NumericalError(msg.str());
    }
  }
  return factors;
}

}  // namespace lcl::io
