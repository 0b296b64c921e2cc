#pragma once
/// @file factor.hpp
/// The contract between factors and optimizers.
///
/// A factor constrains the variables named by `keys()`. Its cost at `values` is `error(values)`:
/// `0.5 ||R r||^2` for a Gaussian residual `r` with square-root information `R`, or
/// `rho(||R r||)` under a robust kernel; a graph's objective is the sum (the same as GTSAM's
/// `NonlinearFactorGraph::error`).
///
/// `linearize(values, out)` fills `out` so that near `values` the cost is approximated by
/// `0.5 || sum_k out.jacobians[k] * delta_k + out.residual ||^2`, where `delta_k` is the right
/// perturbation of variable `keys()[k]` (conventions.hpp). Both are whitened (and, under a
/// robust kernel, scaled by sqrt(w), i.e. one IRLS step). `out` keeps its buffers between
/// calls: an optimizer that passes the same object every iteration causes no allocation.
///
/// Factors are immutable once built and shared between graphs as `FactorPtr`.

#include <memory>
#include <ostream>
#include <vector>

#include "lcl/core/key.hpp"
#include "lcl/core/noise_model.hpp"
#include "lcl/core/values.hpp"

namespace lcl {

/// Whitened Jacobian blocks (one per key, `dim() x tangentDim(key)`) and whitened residual.
struct LinearizedFactor {
  std::vector<MatrixX> jacobians;
  VectorX residual;
};

class Factor;

/// Throws InvalidArgument naming the factor's keys, the block and both shapes unless `lin` has
/// one Jacobian per key, each `factor.dim() x tangentDim(value of the key)`, and a residual of
/// `factor.dim()` entries: what an optimizer checks before it trusts a user factor's output.
void checkLinearizationShape(const Factor& factor, const Values& values,
                             const LinearizedFactor& lin);
/// The same with the tangent dimension of each key given (`tangent_dims[k]` for `keys()[k]`).
void checkLinearizationShape(const Factor& factor, const std::vector<int>& tangent_dims,
                             const LinearizedFactor& lin);

class Factor {
 public:
  explicit Factor(KeyVector keys) : keys_(std::move(keys)) {}
  virtual ~Factor() = default;

  const KeyVector& keys() const { return keys_; }
  /// Residual dimension.
  virtual int dim() const = 0;
  /// Cost at `values` (see the file comment). Throws KeyNotFound / TypeMismatch.
  virtual double error(const Values& values) const = 0;
  /// Whitened linearization at `values` into `out` (see the file comment).
  virtual void linearize(const Values& values, LinearizedFactor& out) const = 0;
  virtual void print(std::ostream& os) const;

 private:
  KeyVector keys_;
};

using FactorPtr = std::shared_ptr<const Factor>;

/// A factor with a Gaussian (optionally robust) noise model on its residual.
class NoiseModelFactor : public Factor {
 public:
  NoiseModelFactor(KeyVector keys, NoiseModel noise_model);

  const NoiseModel& noiseModel() const { return noise_model_; }
  int dim() const override { return noise_model_.dim(); }
  double error(const Values& values) const override;
  void linearize(const Values& values, LinearizedFactor& out) const override;

  /// The residual before whitening and, if `J` is given, its Jacobians with respect to the
  /// right perturbation of each key, in key order (resized here). Used by testing helpers.
  virtual VectorX unwhitenedError(const Values& values,
                                  std::vector<MatrixX>* J = nullptr) const = 0;

 protected:
  /// Whitens `r` and `J` in place and applies the robust IRLS scale.
  void whitenInPlace(VectorX& r, std::vector<MatrixX>& J) const;

 private:
  NoiseModel noise_model_;
};

namespace detail {

/// Multiplies by a factor's square-root information matrix; by its diagonal alone when every
/// off-diagonal entry is zero (the usual sigmas-per-axis noise), a sixth of the products.
template <int D>
class Whitener {
 public:
  explicit Whitener(const MatrixX& sqrt_information);

  Eigen::Matrix<double, D, 1> whiten(const Eigen::Matrix<double, D, 1>& r) const;
  /// `out = scale * sqrt_information * J`, resizing `out` only if its shape differs.
  template <int N>
  void writeWhitened(const Eigen::Matrix<double, D, N>& J, double scale, MatrixX& out) const;

 private:
  Eigen::Matrix<double, D, D> sqrt_information_;
  Eigen::Matrix<double, D, 1> diagonal_;
  bool is_diagonal_ = false;
};

}  // namespace detail

/// Fixed-size base for a factor on one variable: implement `evaluateError`.
template <int D, class T1>
class UnaryFactor : public NoiseModelFactor {
 public:
  static constexpr int kDim1 = Manifold<T1>::kDim;
  using Residual = Eigen::Matrix<double, D, 1>;
  using Jacobian1 = Eigen::Matrix<double, D, kDim1>;

  UnaryFactor(Key key, NoiseModel noise_model);

  /// Unwhitened residual; `J_r_x1` (if non-null) w.r.t. the right perturbation of x1.
  virtual Residual evaluateError(const T1& x1, Jacobian1* J_r_x1 = nullptr) const = 0;

  double error(const Values& values) const override;
  void linearize(const Values& values, LinearizedFactor& out) const override;
  VectorX unwhitenedError(const Values& values, std::vector<MatrixX>* J) const override;

 private:
  detail::Whitener<D> whitener_;
};

/// Fixed-size base for a factor on two variables: implement `evaluateError`.
template <int D, class T1, class T2>
class BinaryFactor : public NoiseModelFactor {
 public:
  static constexpr int kDim1 = Manifold<T1>::kDim;
  static constexpr int kDim2 = Manifold<T2>::kDim;
  using Residual = Eigen::Matrix<double, D, 1>;
  using Jacobian1 = Eigen::Matrix<double, D, kDim1>;
  using Jacobian2 = Eigen::Matrix<double, D, kDim2>;

  BinaryFactor(Key key1, Key key2, NoiseModel noise_model);

  virtual Residual evaluateError(const T1& x1, const T2& x2, Jacobian1* J_r_x1 = nullptr,
                                 Jacobian2* J_r_x2 = nullptr) const = 0;

  double error(const Values& values) const override;
  void linearize(const Values& values, LinearizedFactor& out) const override;
  VectorX unwhitenedError(const Values& values, std::vector<MatrixX>* J) const override;

 private:
  detail::Whitener<D> whitener_;
};

}  // namespace lcl

#include "lcl/core/factor_impl.hpp"
