#include "lcl/core/noise_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

void checkSquareFinite(const MatrixX& M, const char* what) {
  if (M.rows() == 0 || M.rows() != M.cols()) {
    std::ostringstream msg;
    msg << "NoiseModel: " << what << " must be square and non-empty, got " << M.rows() << "x"
        << M.cols();
    throw InvalidArgument(msg.str());
  }
  if (!M.allFinite()) throw NumericalError(std::string("NoiseModel: ") + what + " is not finite");
}

void checkSymmetric(const MatrixX& M, const char* what) {
  const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw NumericalError(std::string("NoiseModel: ") + what + " is not symmetric");
  }
}

// Upper-triangular R with R^T R = A, for symmetric positive definite A.
MatrixX upperCholesky(const MatrixX& A, const char* what) {
  const Eigen::LLT<MatrixX> llt(A);
  if (llt.info() != Eigen::Success) {
    throw NumericalError(std::string("NoiseModel: ") + what + " is not positive definite");
  }
  return llt.matrixU();
}

}  // namespace

NoiseModel NoiseModel::FromCovariance(const MatrixX& covariance) {
  checkSquareFinite(covariance, "covariance");
  checkSymmetric(covariance, "covariance");
  const VectorX variances = covariance.diagonal();
  if (covariance.isApprox(MatrixX(variances.asDiagonal()), 0.0)) {  // exactly diagonal
    if (!(variances.minCoeff() > 0.0)) {
      throw NumericalError("NoiseModel: covariance is not positive definite");
    }
    return NoiseModel(variances.cwiseSqrt().cwiseInverse().asDiagonal());
  }
  // Σ = L L^T  =>  Σ^-1 = L^-T L^-1, so R = L^-1 (lower); re-triangularize through the
  // information matrix to keep R upper-triangular.
  const Eigen::LLT<MatrixX> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw NumericalError("NoiseModel: covariance is not positive definite");
  }
  const MatrixX identity = MatrixX::Identity(covariance.rows(), covariance.cols());
  const MatrixX information = llt.solve(identity);
  return NoiseModel(upperCholesky(0.5 * (information + information.transpose()), "covariance"));
}

NoiseModel NoiseModel::FromInformation(const MatrixX& information) {
  checkSquareFinite(information, "information");
  checkSymmetric(information, "information");
  return NoiseModel(upperCholesky(information, "information"));
}

NoiseModel NoiseModel::FromSqrtInformation(const MatrixX& sqrt_information) {
  checkSquareFinite(sqrt_information, "square-root information");
  // By its condition, not its determinant: a scaled identity is fine at any scale.
  const VectorX sigma = Eigen::JacobiSVD<MatrixX>(sqrt_information).singularValues();
  if (!(sigma.minCoeff() > 1e-13 * sigma.maxCoeff())) {
    throw NumericalError("NoiseModel: square-root information is singular (condition number " +
                         numberForMessage(sigma.maxCoeff() / sigma.minCoeff()) + ")");
  }
  return NoiseModel(sqrt_information);
}

NoiseModel NoiseModel::Diagonal(const VectorX& sigmas) {
  if (sigmas.size() == 0) throw InvalidArgument("NoiseModel::Diagonal: no sigmas");
  for (int i = 0; i < sigmas.size(); ++i) {
    if (!(sigmas[i] > 0.0) || !std::isfinite(sigmas[i])) {
      throw InvalidArgument("NoiseModel::Diagonal: sigma " + std::to_string(i) +
                            " must be finite and > 0, got " + numberForMessage(sigmas[i]));
    }
  }
  return NoiseModel(sigmas.cwiseInverse().asDiagonal());
}

NoiseModel NoiseModel::Isotropic(int dim, double sigma) {
  if (dim <= 0) throw InvalidArgument("NoiseModel::Isotropic: dim must be > 0");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw InvalidArgument("NoiseModel::Isotropic: sigma must be finite and > 0, got " +
                          numberForMessage(sigma));
  }
  return Diagonal(VectorX::Constant(dim, sigma));
}

NoiseModel NoiseModel::withKernel(RobustKernelPtr kernel) const {
  NoiseModel robust = *this;
  robust.kernel_ = std::move(kernel);
  return robust;
}

MatrixX NoiseModel::covariance() const {
  const MatrixX R_inv = sqrt_information_.inverse();
  return R_inv * R_inv.transpose();
}

double NoiseModel::loss(const VectorX& r) const {
  if (r.size() != dim()) {
    throw InvalidArgument("NoiseModel::loss: residual has " + std::to_string(r.size()) +
                          " entries, model has " + std::to_string(dim()));
  }
  return lossOfWhitenedNorm((sqrt_information_ * r).norm());
}

double NoiseModel::lossOfWhitenedNorm(double d) const {
  return kernel_ ? kernel_->loss(d) : 0.5 * d * d;
}

double NoiseModel::robustScale(double d) const {
  return kernel_ ? std::sqrt(kernel_->weight(d)) : 1.0;
}

}  // namespace lcl
