// A random graph written and read back: values, measurements and information survive exactly
// (17 significant digits), through the information permutation both ways.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/g2o.hpp"
#include "temp_dir.hpp"

namespace lcl::io {
namespace {

SE3 randomPose(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Vector6 xi;
  for (int i = 0; i < 6; ++i) xi[i] = 3.0 * normal(rng);
  return SE3::Exp(xi);
}

Matrix6 randomInformation(std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix6 B;
  for (int i = 0; i < 36; ++i) B(i) = uniform(rng);
  const Matrix6 A = B * B.transpose() + 0.1 * Matrix6::Identity();
  return 0.5 * (A + A.transpose());
}

void expectSamePose(const SE3& a, const SE3& b) {
  EXPECT_EQ(a.translation(), b.translation());  // exact: 17 digits round-trip a double
  // The reader renormalizes the quaternion, which may move its last bit.
  EXPECT_LT((a.quaternion().coeffs() - b.quaternion().coeffs()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(G2oRoundTrip, RandomGraphSurvivesExactly) {
  std::mt19937 rng(2024);
  Values values;
  for (std::uint64_t id = 0; id < 60; ++id) values.insert(Key(id * 3 + 1), randomPose(rng));
  const KeyVector keys = values.keys();
  std::vector<G2oEdge> edges;
  std::uniform_int_distribution<std::size_t> pick(0, keys.size() - 1);
  while (edges.size() < 150) {
    const Key from = keys[pick(rng)];
    const Key to = keys[pick(rng)];
    if (from != to) edges.push_back({from, to, randomPose(rng), randomInformation(rng), 0});
  }

  const testing::TempDir dir;
  const std::string path = dir.file("graph.g2o");
  writeG2o(path, values, edges);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const G2oGraph graph = readG2o(path);

  ASSERT_EQ(graph.values.size(), values.size());
  EXPECT_EQ(graph.vertex_order, keys);  // written in increasing key order
  for (const Key key : keys) expectSamePose(graph.values.at<SE3>(key), values.at<SE3>(key));
  ASSERT_EQ(graph.edges.size(), edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    SCOPED_TRACE("edge " + std::to_string(k));
    EXPECT_EQ(graph.edges[k].from, edges[k].from);
    EXPECT_EQ(graph.edges[k].to, edges[k].to);
    expectSamePose(graph.edges[k].T_from_to, edges[k].T_from_to);
    EXPECT_EQ(graph.edges[k].information, edges[k].information);
    EXPECT_EQ(graph.edges[k].line, values.size() + k + 1);
  }
  EXPECT_EQ(graph.repaired_edges, 0u);
}

TEST(G2oWriter, RejectsNonSymmetricInformationAndWritesNothing) {
  Values values;
  values.insert(Key(0), SE3());
  values.insert(Key(1), SE3());
  Matrix6 information = Matrix6::Identity();
  information(0, 4) = 0.5;  // the lower triangle, which g2o would drop, says 0
  const testing::TempDir dir;
  const std::string path = dir.file("out.g2o");
  EXPECT_THROW(writeG2o(path, values, {{Key(0), Key(1), SE3(), information, 0}}), InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(G2oWriter, RejectsNonPoseValuesAndWritesNothing) {
  Values values;
  values.insert(Key(0), SE3());
  values.insert(Key(1), Vector3(1, 2, 3));
  const testing::TempDir dir;
  const std::string path = dir.file("out.g2o");
  EXPECT_THROW(writeG2o(path, values, {}), InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(G2oWriter, UnwritableDestinationThrowsAndLeavesNothing) {
  Values values;
  values.insert(Key(0), SE3());
  const testing::TempDir dir;
  const std::string path = dir.file("missing_dir/out.g2o");
  EXPECT_THROW(writeG2o(path, values, {}), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace lcl::io
