#include "lcl/io/loops.hpp"

#include <Eigen/Cholesky>
#include <cstdint>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/g2o.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

constexpr std::size_t kEdgeFields = 1 + 2 + 7 + 21;

std::size_t parseIndex(const std::string& path, const detail::DataLine& line,
                       const std::string& field) {
  std::int64_t index = 0;
  if (!detail::parseInteger(field, &index) || index < 0) {
    throw ParseError(path, line.number, "frame index '" + field + "' is not an integer >= 0");
  }
  return static_cast<std::size_t>(index);
}

LoopClosure parseEdge(const std::string& path, const detail::DataLine& line,
                      const std::vector<std::string>& fields, double quaternion_tolerance) {
  detail::checkFieldCount(path, line, fields.size(), {kEdgeFields},
                          "'EDGE_SE3:QUAT i j x y z qx qy qz qw' and 21 information entries");
  LoopClosure loop;
  loop.line = line.number;
  loop.i = parseIndex(path, line, fields[1]);
  loop.j = parseIndex(path, line, fields[2]);
  if (loop.i == loop.j) throw ParseError(path, line.number, "loop closure from a frame to itself");
  const std::vector<std::string> numbers(fields.begin() + 3, fields.end());
  const std::vector<double> v = detail::parseNumbers(path, line, numbers, 4);
  const SO3 R =
      detail::rotationFromQuaternion(path, line, v[6], v[3], v[4], v[5], quaternion_tolerance);
  loop.T_i_j = SE3(R, Vector3(v[0], v[1], v[2]));
  detail::checkTranslation(path, line, loop.T_i_j.translation());
  Matrix6 information_g2o;
  std::size_t k = 7;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) {
      information_g2o(r, c) = information_g2o(c, r) = v[k++];
    }
  }
  if (Eigen::LLT<Matrix6>(information_g2o).info() != Eigen::Success) {
    throw ParseError(path, line.number, "information matrix is not positive definite");
  }
  loop.information = informationFromG2o(information_g2o);
  return loop;
}

}  // namespace

std::vector<LoopClosure> readLoopClosures(const std::string& path, double quaternion_tolerance) {
  std::vector<LoopClosure> loops;
  for (const detail::DataLine& line : detail::readDataLines(path)) {
    const std::vector<std::string> fields = detail::splitFields(line.text);
    if (fields[0] == "VERTEX_SE3:QUAT") continue;
    if (fields[0] != "EDGE_SE3:QUAT") {
      throw ParseError(path, line.number, "unexpected tag '" + fields[0] + "'");
    }
    loops.push_back(parseEdge(path, line, fields, quaternion_tolerance));
  }
  return loops;
}

}  // namespace lcl::io
