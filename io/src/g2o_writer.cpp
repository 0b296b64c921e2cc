// g2o writer: 17 significant digits (a double survives the round trip), atomic.
#include <cstdio>
#include <ostream>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/g2o.hpp"

namespace lcl::io {
namespace {

// %.17g reads back as the same double, always.
void writeNumber(std::ostream& out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof(buffer), " %.17g", value);
  out.write(buffer, n);
}

void writePose(std::ostream& out, const SE3& T) {
  const Vector3& t = T.translation();
  const Eigen::Quaterniond& q = T.quaternion();
  for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) writeNumber(out, v);
}

void checkEdge(const G2oEdge& edge) {
  const Matrix6& A = edge.information;
  if (!A.allFinite()) {
    throw InvalidArgument("writeG2o: information of edge " + edge.from.toString() + " -> " +
                          edge.to.toString() + " is not finite");
  }
  // Exact symmetry: g2o keeps only the upper triangle, so any asymmetry would be lost.
  if (A != A.transpose()) {
    throw InvalidArgument("writeG2o: information of edge " + edge.from.toString() + " -> " +
                          edge.to.toString() + " is not symmetric");
  }
}

}  // namespace

void writeG2o(const std::string& path, const Values& values, const std::vector<G2oEdge>& edges) {
  const KeyVector keys = values.keys();
  for (const Key key : keys) {
    if (!std::holds_alternative<SE3>(values.valueAt(key))) {
      throw InvalidArgument("writeG2o: value " + key.toString() + " is a " +
                            typeName(values.valueAt(key)) + ", g2o VERTEX_SE3:QUAT needs an SE3");
    }
  }
  for (const G2oEdge& edge : edges) checkEdge(edge);

  writeFileAtomically(path, [&](std::ostream& out) {
    for (const Key key : keys) {
      out << "VERTEX_SE3:QUAT " << key.raw();
      writePose(out, values.at<SE3>(key));
      out << '\n';
    }
    for (const G2oEdge& edge : edges) {
      out << "EDGE_SE3:QUAT " << edge.from.raw() << ' ' << edge.to.raw();
      writePose(out, edge.T_from_to);
      const Matrix6 information_g2o = informationToG2o(edge.information);
      for (int r = 0; r < 6; ++r) {
        for (int c = r; c < 6; ++c) writeNumber(out, information_g2o(r, c));
      }
      out << '\n';
    }
  });
}

}  // namespace lcl::io
