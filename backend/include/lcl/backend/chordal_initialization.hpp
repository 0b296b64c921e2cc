#pragma once
/// @file chordal_initialization.hpp
/// An initial guess for a pose graph far better than chained odometry.

#include "lcl/backend/factor_graph.hpp"

namespace lcl::backend {

/// Rotations by chordal relaxation (Carlone et al., ICRA 2015) over the BetweenFactor edges of
/// `graph`: minimize sum w ||R_j - R_i R_ij||_F^2 over unconstrained 3x3 matrices with the
/// anchor's rotation fixed, then project each onto SO3. Translations then by linear least
/// squares, `min sum ||t_j - t_i - R_i t_ij||^2_W` with W the edge's translation information,
/// rotations fixed. `anchor` keeps its pose from `initial`. Other factor types are ignored.
/// A robust kernel on an edge (a LoopClosureFactor's, by default) is not applied: every edge
/// counts at its full information, so a false loop closure bends the guess; pass a graph
/// without the doubtful closures to keep them out of it.
/// Returns every key of `initial`; SE3 variables no BetweenFactor reaches keep their initial
/// value. Throws KeyNotFound if `anchor` or an edge's key is missing from `initial`.
Values initializeChordal(const FactorGraph& graph, const Values& initial, Key anchor);

}  // namespace lcl::backend
