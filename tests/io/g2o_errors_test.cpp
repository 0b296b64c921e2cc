// Every malformed input the g2o reader must reject, each with its file:line and problem.
#include <gtest/gtest.h>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/g2o.hpp"
#include "temp_dir.hpp"

namespace lcl::io {
namespace {

using testing::TempDir;

const char* const kVertex0 = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n";
const char* const kVertex1 = "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n";
// Identity information in g2o order, 21 upper-triangle entries.
const char* const kIdentityInfo = "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";

std::string edge(const std::string& ids, const std::string& pose = "1 0 0 0 0 0 1",
                 const std::string& info = kIdentityInfo) {
  return "EDGE_SE3:QUAT " + ids + " " + pose + " " + info + "\n";
}

struct MalformedCase {
  const char* name;
  std::string content;
  std::size_t line;
  const char* problem;
};

std::ostream& operator<<(std::ostream& os, const MalformedCase& c) { return os << c.name; }

class G2oMalformed : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(G2oMalformed, RejectedWithFileLineAndProblem) {
  const MalformedCase& c = GetParam();
  const TempDir dir;
  const std::string path = dir.write("bad.g2o", c.content);
  try {
    readG2o(path);
    FAIL() << "accepted malformed input";
  } catch (const ParseError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), c.line) << message;
    EXPECT_EQ(message.rfind(path + ":" + std::to_string(c.line) + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllProblems, G2oMalformed,
    ::testing::Values(
        MalformedCase{"UnknownTag", std::string(kVertex0) + "VERTEX_SE2 1 0 0 0\n", 2,
                      "unknown tag 'VERTEX_SE2'"},
        MalformedCase{"TruncatedVertex", std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0\n", 2,
                      "expects 8 fields after the tag, got 6 (truncated line)"},
        MalformedCase{"TruncatedEdge",
                      std::string(kVertex0) + kVertex1 + "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0\n", 3,
                      "expects 30 fields after the tag, got 11"},
        MalformedCase{"TrailingField",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1 7\n", 2,
                      "trailing characters after VERTEX_SE3:QUAT record: '7'"},
        MalformedCase{"TrailingGarbageInNumber",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 0 0.5abc 0 0 0 1\n", 2,
                      "field 4: '0.5abc' is not a number"},
        MalformedCase{"PlusMinus", std::string(kVertex0) + "VERTEX_SE3:QUAT 1 +-1 0 0 0 0 0 1\n", 2,
                      "field 2: '+-1' is not a number"},
        MalformedCase{"NaN", std::string(kVertex0) + "VERTEX_SE3:QUAT 1 nan 0 0 0 0 0 1\n", 2,
                      "field 2: non-finite value 'nan'"},
        MalformedCase{"BeyondADouble",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 -1e400 0 0 0 0 1\n", 2,
                      "field 3: non-finite value '-1e400'"},
        MalformedCase{"Hexadecimal", std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0x10 0 0 0 0 0 1\n",
                      2, "field 2: '0x10' is not a number"},
        MalformedCase{
            "InfInInformation",
            std::string(kVertex0) + kVertex1 +
                edge("0 1", "1 0 0 0 0 0 1", "inf 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1"),
            3, "field 10: non-finite value 'inf'"},
        MalformedCase{"PositionBeyondAnyMap",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 1 1e9 0 0 0 0 0 1\n", 2,
                      "translation (1e+09, 0, 0) is beyond 1e8 m: corrupt input?"},
        MalformedCase{"EdgeTranslationBeyondAnyMap",
                      std::string(kVertex0) + kVertex1 + edge("0 1", "0 0 -2e300 0 0 0 1"), 3,
                      "is beyond 1e8"},
        MalformedCase{"ZeroQuaternion", std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 0\n",
                      2, "zero quaternion"},
        MalformedCase{"NonUnitQuaternion",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1.01\n", 2,
                      "quaternion is not unit (norm 1.01)"},
        MalformedCase{"NonUnitEdgeQuaternion",
                      std::string(kVertex0) + kVertex1 + edge("0 1", "1 0 0 0.5 0.5 0.5 0.6"), 3,
                      "quaternion is not unit"},
        MalformedCase{"DuplicateVertex", std::string(kVertex0) + kVertex1 + kVertex1, 3,
                      "duplicate vertex 1 (first defined on line 2)"},
        MalformedCase{"NegativeId", std::string(kVertex0) + "VERTEX_SE3:QUAT -1 0 0 0 0 0 0 1\n", 2,
                      "vertex id must be a non-negative integer, got '-1'"},
        MalformedCase{"NegativeEdgeId", std::string(kVertex0) + kVertex1 + edge("-1 1"), 3,
                      "field 1: vertex id must be a non-negative integer, got '-1'"},
        MalformedCase{"FractionalEdgeId", std::string(kVertex0) + kVertex1 + edge("0 1.5"), 3,
                      "field 2: vertex id must be a non-negative integer, got '1.5'"},
        MalformedCase{"IdBeyondAKeyIndex",
                      std::string(kVertex0) + "VERTEX_SE3:QUAT 72057594037927936 0 0 0 0 0 0 1\n",
                      2, "vertex id 72057594037927936 is beyond 2^56 - 1"},
        MalformedCase{"EdgeToMissingVertex", std::string(kVertex0) + kVertex1 + edge("1 7"), 3,
                      "edge refers to vertex 7, which the file does not define"},
        MalformedCase{"SelfLoop", std::string(kVertex0) + edge("0 0"), 2,
                      "edge from vertex 0 to itself"},
        MalformedCase{
            "IndefiniteInformation",
            std::string(kVertex0) + kVertex1 +
                edge("0 1", "1 0 0 0 0 0 1", "1 0 0 0 0 0 1 0 0 0 0 -1 0 0 0 1 0 0 1 0 1"),
            3, "information matrix is not positive definite (smallest eigenvalue -1)"},
        MalformedCase{"SingularInformation",
                      std::string(kVertex0) + kVertex1 +
                          edge("0 1", "1 0 0 0 0 0 1", "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 0"),
                      3, "not positive definite"},
        MalformedCase{"FirstProblemWins",
                      std::string(kVertex0) + "BOGUS\n" + "VERTEX_SE3:QUAT 1 nan 0 0 0 0 0 1\n", 2,
                      "unknown tag 'BOGUS'"}),
    [](const ::testing::TestParamInfo<MalformedCase>& param_info) {
      return param_info.param.name;
    });

TEST(G2oReader, MissingFileNamesThePath) {
  const TempDir dir;
  const std::string path = dir.file("absent.g2o");
  try {
    readG2o(path);
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(G2oReader, SlightlyNonUnitQuaternionIsNormalized) {
  const TempDir dir;
  // Norm 1 + 5e-4: within the 1e-3 tolerance (files with 6 printed digits look like this).
  const std::string path = dir.write("ok.g2o", "VERTEX_SE3:QUAT 3 1 2 3 0 0 0.6 0.8004\n");
  const G2oGraph graph = readG2o(path);
  const Eigen::Quaterniond q = graph.values.at<SE3>(Key(3)).quaternion();
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(q.z(), 0.6 / std::hypot(0.6, 0.8004), 1e-15);
}

TEST(G2oReader, NumbersMayCarryALeadingPlusAsTrajectoryFilesMay) {
  const TempDir dir;
  const std::string path = dir.write("plus.g2o", "VERTEX_SE3:QUAT 3 +1.5 -2 +3e1 0 0 0 +1\n");
  const G2oGraph graph = readG2o(path);
  EXPECT_EQ(graph.values.at<SE3>(Key(3)).translation(), Vector3(1.5, -2.0, 30.0));
}

TEST(G2oReader, SkipsBlankAndCommentLinesAndCountsThem) {
  const TempDir dir;
  const std::string path =
      dir.write("c.g2o", std::string("# comment\n\n") + kVertex0 + "  \r\n" + "VERTEX_SE2 x\n");
  try {
    readG2o(path);
    FAIL() << "accepted unknown tag";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 5u) << e.what();
  }
}

TEST(G2oReader, EdgeMayPrecedeItsVertices) {
  const TempDir dir;
  const std::string path = dir.write("order.g2o", edge("0 1") + kVertex1 + kVertex0);
  const G2oGraph graph = readG2o(path);
  ASSERT_EQ(graph.edges.size(), 1u);
  EXPECT_EQ(graph.edges[0].line, 1u);
  EXPECT_EQ(graph.vertex_order, (KeyVector{Key(1), Key(0)}));
}

}  // namespace
}  // namespace lcl::io
