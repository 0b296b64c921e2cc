#pragma once
/// @file manifold.hpp
/// What the optimizers need of a variable type: its tangent dimension, `retract`
/// (`x ⊕ delta`) and `local` (`y ⊖ x`), with `retract(x, local(x, y)) == y`.
/// Lie groups use the right perturbation of conventions.hpp; vectors use addition.

#include "lcl/core/se3.hpp"

namespace lcl {

template <class T>
struct Manifold;

template <>
struct Manifold<SE3> {
  static constexpr int kDim = 6;
  using Tangent = Vector6;
  static SE3 retract(const SE3& x, const Tangent& delta) { return x.retract(delta); }
  static Tangent local(const SE3& x, const SE3& y) { return x.localCoordinates(y); }
};

template <>
struct Manifold<SO3> {
  static constexpr int kDim = 3;
  using Tangent = Vector3;
  static SO3 retract(const SO3& x, const Tangent& delta) { return x.retract(delta); }
  static Tangent local(const SO3& x, const SO3& y) { return x.localCoordinates(y); }
};

template <int N>
struct Manifold<Eigen::Matrix<double, N, 1>> {
  static constexpr int kDim = N;
  using Tangent = Eigen::Matrix<double, N, 1>;
  static Tangent retract(const Tangent& x, const Tangent& delta) { return x + delta; }
  static Tangent local(const Tangent& x, const Tangent& y) { return y - x; }
};

}  // namespace lcl
