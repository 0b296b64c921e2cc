#pragma once
// Template definitions of UnaryFactor and BinaryFactor; included by factor.hpp only.

#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace detail {

/// Throws InvalidArgument if the noise model's dimension is not the residual's.
void checkNoiseDim(const NoiseModel& noise_model, int residual_dim, const KeyVector& keys);

/// Writes `scale * sqrt_info * J` into `out`, resizing only if its shape differs.
template <int D, int N>
void writeWhitened(const Eigen::Matrix<double, D, D>& sqrt_info,
                   const Eigen::Matrix<double, D, N>& J, double scale, MatrixX& out) {
  out.resize(D, N);
  // Through a fixed-size view: assigning to the dynamic matrix takes a slower generic path.
  Eigen::Map<Eigen::Matrix<double, D, N>>(out.data()).noalias() = scale * (sqrt_info * J);
}

}  // namespace detail

template <int D, class T1>
UnaryFactor<D, T1>::UnaryFactor(Key key, NoiseModel noise_model)
    : NoiseModelFactor({key}, std::move(noise_model)) {
  detail::checkNoiseDim(noiseModel(), D, keys());
  sqrt_information_ = noiseModel().sqrtInformation();
}

template <int D, class T1>
double UnaryFactor<D, T1>::error(const Values& values) const {
  const Residual r = evaluateError(values.at<T1>(keys()[0]));
  return noiseModel().lossOfWhitenedNorm((sqrt_information_ * r).norm());
}

template <int D, class T1>
void UnaryFactor<D, T1>::linearize(const Values& values, LinearizedFactor& out) const {
  Jacobian1 J1;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), &J1);
  Residual r_white;
  r_white.noalias() = sqrt_information_ * r;
  const double scale = noiseModel().robustScale(r_white.norm());
  out.residual = scale * r_white;
  out.jacobians.resize(1);
  detail::writeWhitened(sqrt_information_, J1, scale, out.jacobians[0]);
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
    : NoiseModelFactor({key1, key2}, std::move(noise_model)) {
  detail::checkNoiseDim(noiseModel(), D, keys());
  if (key1 == key2) {
    throw InvalidArgument("binary factor on " + key1.toString() + " twice");
  }
  sqrt_information_ = noiseModel().sqrtInformation();
}

template <int D, class T1, class T2>
double BinaryFactor<D, T1, T2>::error(const Values& values) const {
  const Residual r = evaluateError(values.at<T1>(keys()[0]), values.at<T2>(keys()[1]));
  return noiseModel().lossOfWhitenedNorm((sqrt_information_ * r).norm());
}

template <int D, class T1, class T2>
void BinaryFactor<D, T1, T2>::linearize(const Values& values, LinearizedFactor& out) const {
  Jacobian1 J1;
  Jacobian2 J2;
  const Residual r = evaluateError(values.at<T1>(keys()[0]), values.at<T2>(keys()[1]), &J1, &J2);
  Residual r_white;
  r_white.noalias() = sqrt_information_ * r;
  const double scale = noiseModel().robustScale(r_white.norm());
  out.residual = scale * r_white;
  out.jacobians.resize(2);
  detail::writeWhitened(sqrt_information_, J1, scale, out.jacobians[0]);
  detail::writeWhitened(sqrt_information_, J2, scale, out.jacobians[1]);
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
