#pragma once
/// @file noise_model.hpp
/// Gaussian noise on a residual, optionally wrapped in a robust kernel. Internally one
/// representation: a square-root information `R` with `R^T R = Σ^-1` (upper triangular
/// unless given as such to FromSqrtInformation), so that the whitened residual is `R r`.
/// Build one from a covariance, an information matrix, a square-root information, per-axis
/// sigmas or one sigma.
/// Covariances of poses are in the tangent order of conventions.hpp: [omega; v].

#include <memory>

#include "lcl/core/conventions.hpp"
#include "lcl/core/robust_kernel.hpp"

namespace lcl {

class NoiseModel {
 public:
  /// Throws NumericalError unless `covariance` is finite, symmetric and positive definite.
  static NoiseModel FromCovariance(const MatrixX& covariance);
  /// Throws NumericalError unless `information` is finite, symmetric and positive definite.
  static NoiseModel FromInformation(const MatrixX& information);
  /// `R` must be square, finite and invertible (condition number below 1e13); it need not be
  /// triangular. Throws NumericalError otherwise.
  static NoiseModel FromSqrtInformation(const MatrixX& sqrt_information);
  /// Independent axes; every sigma finite and > 0.
  static NoiseModel Diagonal(const VectorX& sigmas);
  /// `dim` axes of one sigma.
  static NoiseModel Isotropic(int dim, double sigma);

  /// The same Gaussian with a robust kernel on its whitened norm.
  NoiseModel withKernel(RobustKernelPtr kernel) const;

  int dim() const { return static_cast<int>(sqrt_information_.rows()); }
  const MatrixX& sqrtInformation() const { return sqrt_information_; }
  MatrixX information() const { return sqrt_information_.transpose() * sqrt_information_; }
  MatrixX covariance() const;
  const RobustKernelPtr& kernel() const { return kernel_; }
  bool isRobust() const { return kernel_ != nullptr; }

  /// `R r`.
  VectorX whiten(const VectorX& r) const { return sqrt_information_ * r; }
  /// Loss of a residual: `0.5 ||R r||^2`, or `rho(||R r||)` with a kernel.
  double loss(const VectorX& r) const;
  /// Loss of a whitened norm `d`: `0.5 d^2` or `rho(d)`.
  double lossOfWhitenedNorm(double d) const;
  /// IRLS scale `sqrt(w(d))` applied to whitened residual and Jacobian (1 without a kernel).
  double robustScale(double d) const;

 private:
  explicit NoiseModel(MatrixX sqrt_information) : sqrt_information_(std::move(sqrt_information)) {}

  MatrixX sqrt_information_;
  RobustKernelPtr kernel_;
};

}  // namespace lcl
