#pragma once
// Template definitions of UnaryFactor and BinaryFactor; included by factor.hpp only.

#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace detail {

/// The noise model's square-root information; throws InvalidArgument if its dimension is not
/// the residual's.
const MatrixX& checkedSqrtInformation(const NoiseModel& noise_model, int residual_dim,
                                      const KeyVector& keys);

template <int D>
Whitener<D>::Whitener(const MatrixX& sqrt_information) : sqrt_information_(sqrt_information) {
  diagonal_ = sqrt_information_.diagonal();
  is_diagonal_ = (sqrt_information_ - Eigen::Matrix<double, D, D>(diagonal_.asDiagonal()))
                     .cwiseAbs()
                     .maxCoeff() == 0.0;
}

template <int D>
Eigen::Matrix<double, D, 1> Whitener<D>::whiten(const Eigen::Matrix<double, D, 1>& r) const {
  if (is_diagonal_) return diagonal_.cwiseProduct(r);
  return sqrt_information_ * r;
}

template <int D>
template <int N>
void Whitener<D>::writeWhitened(const Eigen::Matrix<double, D, N>& J, double scale,
                                MatrixX& out) const {
  out.resize(D, N);
  // Through a fixed-size view: assigning to the dynamic matrix takes a slower generic path.
  Eigen::Map<Eigen::Matrix<double, D, N>> whitened(out.data());
  if (is_diagonal_) {
    whitened.noalias() = (scale * diagonal_).asDiagonal() * J;
  } else {
    whitened.noalias() = scale * (sqrt_information_ * J);
  }
}

}  // namespace detail

template <int D, class T1>
UnaryFactor<D, T1>::UnaryFactor(Key key, NoiseModel noise_model)
    : NoiseModelFactor({key}, std::move(noise_model)),
      whitener_(detail::checkedSqrtInformation(noiseModel(), D, keys())) {}

template <int D, class T1>
double UnaryFactor<D, T1>::error(const Values& values) const {
  const Residual r = evaluateError(values.at<T1>(keys()[0]));
  return noiseModel().lossOfWhitenedNorm(whitener_.whiten(r).norm());
}

template <int D, class T1>
void UnaryFactor<D, T1>::linearize(const Values& values, LinearizedFactor& out) const {
  Jacobian1 J1;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), &J1);
  const Residual r_white = whitener_.whiten(r);
  const double scale = noiseModel().robustScale(r_white.norm());
  out.residual = scale * r_white;
  out.jacobians.resize(1);
  whitener_.writeWhitened(J1, scale, out.jacobians[0]);
}

template <int D, class T1>
VectorX UnaryFactor<D, T1>::unwhitenedError(const Values& values, std::vector<MatrixX>* J) const {
  Jacobian1 J1;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), J ? &J1 : nullptr);
  if (J) *J = {J1};
  return r;
}

template <int D, class T1, class T2>
BinaryFactor<D, T1, T2>::BinaryFactor(Key key1, Key key2, NoiseModel noise_model)
    : NoiseModelFactor({key1, key2}, std::move(noise_model)),
      whitener_(detail::checkedSqrtInformation(noiseModel(), D, keys())) {
  if (key1 == key2) {
    throw InvalidArgument("binary factor on " + key1.toString() + " twice");
  }
}

template <int D, class T1, class T2>
double BinaryFactor<D, T1, T2>::error(const Values& values) const {
  const Residual r = evaluateError(values.at<T1>(keys()[0]), values.at<T2>(keys()[1]));
  return noiseModel().lossOfWhitenedNorm(whitener_.whiten(r).norm());
}

template <int D, class T1, class T2>
void BinaryFactor<D, T1, T2>::linearize(const Values& values, LinearizedFactor& out) const {
  Jacobian1 J1;
  Jacobian2 J2;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), values.at<T2>(keys()[1]), &J1, &J2);
  const Residual r_white = whitener_.whiten(r);
  const double scale = noiseModel().robustScale(r_white.norm());
  out.residual = scale * r_white;
  out.jacobians.resize(2);
  whitener_.writeWhitened(J1, scale, out.jacobians[0]);
  whitener_.writeWhitened(J2, scale, out.jacobians[1]);
}

template <int D, class T1, class T2>
VectorX BinaryFactor<D, T1, T2>::unwhitenedError(const Values& values,
                                                 std::vector<MatrixX>* J) const {
  Jacobian1 J1;
  Jacobian2 J2;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), values.at<T2>(keys()[1]),
                                   J ? &J1 : nullptr, J ? &J2 : nullptr);
  if (J) *J = {J1, J2};
  return r;
}

}  // namespace lcl
