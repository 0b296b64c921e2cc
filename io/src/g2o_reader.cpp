// g2o reader: the whole file is read into one buffer and parsed line by line with
// std::from_chars (no locale, no streams), so that cubicle's 16869 edges take milliseconds.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ios>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/g2o.hpp"
#include "trajectory_parsing.hpp"

namespace lcl::io {
namespace {

constexpr std::string_view kVertexTag = "VERTEX_SE3:QUAT";
constexpr std::string_view kEdgeTag = "EDGE_SE3:QUAT";
constexpr std::size_t kVertexFields = 1 + 1 + 7;     // tag, id, pose
constexpr std::size_t kEdgeFields = 1 + 2 + 7 + 21;  // tag, ids, pose, information
constexpr double kQuaternionNormTolerance = 1e-3;

std::string readWholeFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw Error("cannot read '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open '" + path + "': " + std::strerror(errno));
  std::string content;  // read in chunks: pipes cannot seek to find the size
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    content.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error("cannot read '" + path + "': " + std::strerror(errno));
  if (content.rfind("\xEF\xBB\xBF", 0) == 0) content.erase(0, 3);  // UTF-8 byte order mark
  return content;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The tokens of one line and where they came from, with typed accessors that raise
// ParseError naming file, line and field.
class LineParser {
 public:
  explicit LineParser(const std::string& file) : file_(file) {}

  void reset(std::string_view text, std::size_t line) {
    line_ = line;
    tokens_.clear();
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && isSpace(text[i])) ++i;
      const std::size_t start = i;
      while (i < text.size() && !isSpace(text[i])) ++i;
      if (i > start) tokens_.push_back(text.substr(start, i - start));
    }
  }

  bool empty() const { return tokens_.empty(); }
  std::string_view tag() const { return tokens_[0]; }
  std::size_t line() const { return line_; }

  void expectFieldCount(std::size_t expected) const {
    if (tokens_.size() < expected) {
      fail(std::string(tag()) + " expects " + std::to_string(expected - 1) +
           " fields after the tag, got " + std::to_string(tokens_.size() - 1) +
           " (truncated line)");
    }
    if (tokens_.size() > expected) {
      fail("trailing characters after " + std::string(tag()) + " record: '" +
           std::string(tokens_[expected]) + "'");
    }
  }

  std::uint64_t id(std::size_t field) const {
    const std::string_view token = tokens_[field];
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) {
      fail("field " + std::to_string(field) + ": vertex id must be a non-negative integer, got '" +
           std::string(token) + "'");
    }
    if (value > Key::kIndexMask) {
      fail("field " + std::to_string(field) + ": vertex id " + std::string(token) +
           " is beyond 2^56 - 1, the largest index a Key holds");
    }
    return value;
  }

  double number(std::size_t field) const {
    const std::string_view token = tokens_[field];
    double value = 0.0;
    if (!detail::parseDecimal(token, value)) {
      fail("field " + std::to_string(field) + ": '" + std::string(token) + "' is not a number");
    }
    if (!std::isfinite(value)) {
      fail("field " + std::to_string(field) + ": non-finite value '" + std::string(token) + "'");
    }
    return value;
  }

  /// `x y z qx qy qz qw` starting at `field`; the quaternion is normalized.
  SE3 pose(std::size_t field) const {
    const Vector3 t(number(field), number(field + 1), number(field + 2));
    if (!(t.cwiseAbs().maxCoeff() <= detail::kMaxCoordinateM)) {
      fail("translation (" + numberForMessage(t.x()) + ", " + numberForMessage(t.y()) + ", " +
           numberForMessage(t.z()) + ") is beyond 1e8 m: corrupt input?");
    }
    Eigen::Quaterniond q(number(field + 6), number(field + 3), number(field + 4),
                         number(field + 5));
    const double norm = q.norm();
    if (norm == 0.0) fail("zero quaternion");
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
      std::ostringstream msg;
      msg << "quaternion is not unit (norm " << norm << ")";
      fail(msg.str());
    }
    q.coeffs() /= norm;
    return SE3(q, t);
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw ParseError(file_, line_, problem);
  }

 private:
  const std::string& file_;
  std::size_t line_ = 0;
  std::vector<std::string_view> tokens_;
};

// Reads the 21 upper-triangle entries (g2o order) into a symmetric matrix in lcl order.
Matrix6 parseInformation(const LineParser& parser, std::size_t field) {
  Matrix6 information_g2o;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) {
      information_g2o(r, c) = information_g2o(c, r) = parser.number(field++);
    }
  }
  return informationFromG2o(information_g2o);
}

bool isPositiveDefinite(const Matrix6& A) {
  return Eigen::LLT<Matrix6>(A).info() == Eigen::Success;
}

// True if every eigenvalue of the positive definite `A` is at least `relative_floor` times
// the largest: a cheap sufficient test (trace >= lambda_max), exact test only if it fails.
bool aboveRelativeFloor(const Matrix6& A, double relative_floor) {
  const Matrix6 shifted = A - (relative_floor * A.trace()) * Matrix6::Identity();
  if (isPositiveDefinite(shifted)) return true;
  const Vector6 lambda =
      Eigen::SelfAdjointEigenSolver<Matrix6>(A, Eigen::EigenvaluesOnly).eigenvalues();
  return lambda[0] >= relative_floor * lambda[5];
}

class G2oParser {
 public:
  G2oParser(const std::string& path, const G2oReadOptions& options)
      : options_(options), path_(path), parser_(path_) {}

  G2oGraph parse(const std::string& text) {
    // One record a line: reserving for all of them avoids regrowing 200-byte edges.
    const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    graph_.edges.reserve(lines);
    graph_.vertex_order.reserve(lines);
    vertex_lines_.reserve(lines);
    std::size_t line = 0;
    std::size_t begin = 0;
    while (begin < text.size()) {
      const char* newline =
          static_cast<const char*>(std::memchr(text.data() + begin, '\n', text.size() - begin));
      const std::size_t end =
          newline ? static_cast<std::size_t>(newline - text.data()) : text.size();
      parseLine(std::string_view(text.data() + begin, end - begin), ++line);
      begin = end + 1;
    }
    checkEdgeVertices();
    return std::move(graph_);
  }

 private:
  void parseLine(std::string_view text, std::size_t line) {
    parser_.reset(text, line);
    if (parser_.empty() || parser_.tag()[0] == '#') return;
    if (parser_.tag() == kVertexTag) {
      parseVertex();
    } else if (parser_.tag() == kEdgeTag) {
      parseEdge();
    } else {
      parser_.fail("unknown tag '" + std::string(parser_.tag()) + "' (expected " +
                   std::string(kVertexTag) + " or " + std::string(kEdgeTag) + ")");
    }
  }

  void parseVertex() {
    parser_.expectFieldCount(kVertexFields);
    const std::uint64_t id = parser_.id(1);
    const SE3 T_world_vertex = parser_.pose(2);
    const auto [it, inserted] = vertex_lines_.emplace(id, parser_.line());
    if (!inserted) {
      parser_.fail("duplicate vertex " + std::to_string(id) + " (first defined on line " +
                   std::to_string(it->second) + ")");
    }
    graph_.values.insert(Key(id), T_world_vertex);
    graph_.vertex_order.push_back(Key(id));
    graph_.vertex_lines.push_back(parser_.line());
  }

  void parseEdge() {
    parser_.expectFieldCount(kEdgeFields);
    G2oEdge edge;
    const std::uint64_t from = parser_.id(1);
    const std::uint64_t to = parser_.id(2);
    if (from == to) parser_.fail("edge from vertex " + std::to_string(from) + " to itself");
    edge.from = Key(from);
    edge.to = Key(to);
    edge.T_from_to = parser_.pose(3);
    edge.information = parseInformation(parser_, 10);
    edge.line = parser_.line();
    checkInformation(edge.information);
    graph_.edges.push_back(edge);
  }

  void checkInformation(Matrix6& information) {
    if (!options_.repair_information) {
      if (!isPositiveDefinite(information)) {
        const double lambda_min =
            Eigen::SelfAdjointEigenSolver<Matrix6>(information, Eigen::EigenvaluesOnly)
                .eigenvalues()[0];
        std::ostringstream msg;
        msg << "information matrix is not positive definite (smallest eigenvalue " << lambda_min
            << "); read with repair_information (lcl optimize --repair-information) to repair it";
        parser_.fail(msg.str());
      }
      return;
    }
    if (isPositiveDefinite(information) &&
        aboveRelativeFloor(information, options_.repair_relative_floor)) {
      return;
    }
    try {
      if (repairInformation(information, options_.repair_relative_floor)) ++graph_.repaired_edges;
    } catch (const NumericalError& e) {
      parser_.fail(e.what());
    }
  }

  // An edge may name a vertex defined later in the file; checked once everything is read.
  void checkEdgeVertices() const {
    for (const G2oEdge& edge : graph_.edges) {
      for (const Key key : {edge.from, edge.to}) {
        if (vertex_lines_.count(key.raw()) == 0) {
          throw ParseError(file(), edge.line,
                           "edge refers to vertex " + std::to_string(key.raw()) +
                               ", which the file does not define");
        }
      }
    }
  }

  const std::string& file() const { return path_; }

  G2oReadOptions options_;
  std::string path_;
  LineParser parser_;  // refers to path_
  G2oGraph graph_;
  std::unordered_map<std::uint64_t, std::size_t> vertex_lines_;
};

}  // namespace

G2oGraph readG2o(const std::string& path, const G2oReadOptions& options) {
  options.validate();
  const std::string text = readWholeFile(path);
  return G2oParser(path, options).parse(text);
}

}  // namespace lcl::io
