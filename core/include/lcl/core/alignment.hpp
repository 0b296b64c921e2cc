#pragma once
/// @file alignment.hpp
/// Least-squares rigid alignment of corresponding point sets (Kabsch / Umeyama without scale):
/// the `T_a_b` minimizing `sum_k w_k ||p_a[k] - T_a_b * p_b[k]||^2`. Used for SE3 trajectory
/// alignment in eval and for SCR pose estimation from predicted scene coordinates.

#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl {

/// Throws InvalidArgument if the sets differ in size, have fewer than 3 points, or the weights
/// (optional, one per point, >= 0) do not match; NumericalError if the points are not finite.
/// For degenerate (collinear) sets the rotation about the degenerate axis is arbitrary.
SE3 alignRigid(const std::vector<Vector3>& p_a, const std::vector<Vector3>& p_b,
               const std::vector<double>* weights = nullptr);

/// The same alignment of the poses' positions, `T_a_b` with `p_a[k] ≈ T_a_b p_b[k]`, with the
/// orientations (`R_a[k] ≈ R_a_b R_b[k]`, chordal) weighted 1e-6 of the positions' spread as a
/// tie-breaker: they decide the rotation where the positions leave it free or nearly so (all
/// at one place, or on a line, with noise) and move it elsewhere by about 1e-6 rad at most.
SE3 alignRigid(const std::vector<SE3>& T_a, const std::vector<SE3>& T_b);

}  // namespace lcl
