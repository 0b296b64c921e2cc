#pragma once
/// @file g2o.hpp
/// Reading and writing 3D pose graphs in g2o's text format:
///
///     VERTEX_SE3:QUAT id x y z qx qy qz qw
///     EDGE_SE3:QUAT i j x y z qx qy qz qw I11 I12 ... I16 I22 ... I66
///
/// A vertex is `T_world_id` (translation, then a unit quaternion in x y z w order); an edge is
/// the measured `T_i_j` with the 21 upper-triangle entries (row by row) of its 6x6 information
/// matrix. g2o orders that matrix [translation; rotation]; lcl's tangent is [omega; v]
/// (conventions.hpp), so the reader and writer permute it (informationFromG2o /
/// informationToG2o). Vertex ids become plain keys `Key(id)`.
///
/// The reader is strict: the first problem in the file raises ParseError `file:line: problem`
/// (problems local to one line in file order; an edge whose vertex appears nowhere in the file
/// is reported once the whole file has been read, since vertices may follow edges). Blank lines
/// and lines starting with `#` are skipped. See docs/g2o.md.

#include <cstddef>
#include <string>
#include <vector>

#include "lcl/core/factor.hpp"
#include "lcl/core/key.hpp"
#include "lcl/core/se3.hpp"
#include "lcl/core/values.hpp"

namespace lcl::io {

/// One `EDGE_SE3:QUAT`: the measured pose of vertex `to` in the frame of vertex `from`.
struct G2oEdge {
  Key from;
  Key to;
  /// Measured `T_from_to` (m, unit quaternion).
  SE3 T_from_to;
  /// Information over lcl's [omega; v] tangent of the between residual (already permuted
  /// from g2o's [translation; rotation] order; symmetric positive definite).
  Matrix6 information = Matrix6::Identity();
  /// 1-based line in the file it was read from; 0 if it was not read from a file.
  std::size_t line = 0;
};

/// A whole g2o file.
struct G2oGraph {
  /// `T_world_id` of every vertex: the initial guess stored in the file.
  Values values;
  /// Edges in file order.
  std::vector<G2oEdge> edges;
  /// Vertex keys in file order (the first one is the usual anchor).
  KeyVector vertex_order;
  /// 1-based line of each vertex of vertex_order; empty if not read from a file.
  std::vector<std::size_t> vertex_lines;
  /// Number of edges whose information was repaired (G2oReadOptions::repair_information).
  std::size_t repaired_edges = 0;
};

struct G2oReadOptions {
  /// Raise eigenvalues of an edge's information below `repair_relative_floor` times its
  /// largest eigenvalue to that floor, instead of rejecting indefinite matrices. Off by
  /// default: without it the first edge that is not positive definite is an error.
  bool repair_information = false;
  /// Floor of the repair, relative to the largest eigenvalue; in (0, 1).
  double repair_relative_floor = 1e-6;

  /// Throws InvalidArgument naming the field if a value is out of range.
  void validate() const;
};

/// Reads `path`. Throws ParseError (`path:line: problem`) for malformed content and lcl::Error
/// if the file cannot be opened or read.
G2oGraph readG2o(const std::string& path, const G2oReadOptions& options = {});

/// Writes the SE3 `values` (in increasing key order, as `Key::raw()` ids) and `edges` to
/// `path` with 17 significant digits, atomically (atomic_file.hpp). Throws InvalidArgument if a
/// value is not an SE3 or an edge's information is not symmetric (g2o stores only its upper
/// triangle), and lcl::Error if the file cannot be written; nothing is left at `path` then.
void writeG2o(const std::string& path, const Values& values, const std::vector<G2oEdge>& edges);

/// One BetweenFactor per edge (noise model NoiseModel::FromInformation). Throws NumericalError
/// naming the edge (and its line) if an information matrix is not positive definite.
std::vector<FactorPtr> makeBetweenFactors(const std::vector<G2oEdge>& edges);

/// Information (or covariance) from g2o's [translation; rotation] order to lcl's
/// [omega; v]: `P A P^T` with P swapping the two 3x3 blocks.
Matrix6 informationFromG2o(const Matrix6& information_g2o);
/// The inverse of informationFromG2o (the block swap is its own inverse).
Matrix6 informationToG2o(const Matrix6& information_lcl);

/// The reader's repair of a symmetric information matrix: eigenvalues below
/// `relative_floor * lambda_max` are raised to that value (eigenvectors kept). Returns false,
/// leaving `information` alone, if none was below. Throws NumericalError if lambda_max <= 0.
bool repairInformation(Matrix6& information, double relative_floor);

}  // namespace lcl::io
