#pragma once
/// @file loops.hpp
/// Loop closures between frame indices, as g2o edges (e.g. exported by a SLAM system):
///
///     EDGE_SE3:QUAT i j x y z qx qy qz qw I11 I12 ... I16 I22 ... I66
///
/// `i`, `j` are frame indices (0-based rows of the trajectory they belong to); the pose is the
/// measured `T_i_j` (frame j in frame i); the 21 numbers are the upper triangle, row by row, of
/// the information in g2o's [translation; rotation] order, permuted here to lcl's [omega; v]
/// (informationFromG2o in g2o.hpp). `VERTEX_SE3:QUAT` lines are skipped (a whole g2o graph may
/// be given); any other tag is an error. The information must be symmetric positive definite.

#include <cstddef>
#include <string>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::io {

/// One loop closure.
struct LoopClosure {
  std::size_t i = 0;
  std::size_t j = 0;
  /// Measured pose of frame j in frame i.
  SE3 T_i_j;
  /// Information over lcl's [omega; v] tangent of the between residual.
  Matrix6 information = Matrix6::Identity();
  /// Line of the file it was read from (1-based; 0 if not read from a file).
  std::size_t line = 0;
};

/// Reads every `EDGE_SE3:QUAT` of `path`. Throws ParseError `file:line: problem` (bad count,
/// non-finite number, negative index, i == j, quaternion off unit, information not positive
/// definite), lcl::Error if unreadable. An empty file gives no loop closures.
std::vector<LoopClosure> readLoopClosures(const std::string& path,
                                          double quaternion_tolerance = 1e-2);

}  // namespace lcl::io
