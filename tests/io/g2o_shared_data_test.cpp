// The standard benchmark files as published: cubicle's indefinite information matrices must be
// rejected or repaired (5021 of 16869), parking-garage's nearly singular ones accepted.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/g2o.hpp"
#include "shared_data.hpp"

namespace lcl::io {
namespace {

std::string sharedGraph(const std::string& name) {
  return std::string(LCL_SHARED_DATA_DIR) + "/posegraph/" + name;
}

TEST(G2oSharedData, CubicleIsRejectedWithoutRepair) {
  const std::string path = sharedGraph("cubicle.g2o");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  try {
    readG2o(path);
    FAIL() << "cubicle's indefinite information was accepted";
  } catch (const ParseError& e) {
    EXPECT_GT(e.line(), 5750u) << e.what();  // an edge line, after the 5750 vertices
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos);
  }
}

TEST(G2oSharedData, CubicleRepairCounts5021Edges) {
  const std::string path = sharedGraph("cubicle.g2o");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  G2oReadOptions options;
  options.repair_information = true;
  const G2oGraph graph = readG2o(path, options);
  EXPECT_EQ(graph.values.size(), 5750u);
  EXPECT_EQ(graph.edges.size(), 16869u);
  EXPECT_EQ(graph.repaired_edges, 5021u);
  EXPECT_NO_THROW(makeBetweenFactors(graph.edges));
}

TEST(G2oSharedData, ParkingGarageNearlySingularEdgesAreAccepted) {
  const std::string path = sharedGraph("parking-garage.g2o");
  LCL_SKIP_UNLESS_SHARED_FILE(path);
  const G2oGraph graph = readG2o(path);
  EXPECT_EQ(graph.values.size(), 1661u);
  ASSERT_EQ(graph.edges.size(), 6275u);
  int nearly_singular = 0;
  double smallest = 1.0;
  for (const G2oEdge& edge : graph.edges) {
    const double lambda_min =
        Eigen::SelfAdjointEigenSolver<Matrix6>(edge.information).eigenvalues()[0];
    EXPECT_GT(lambda_min, 0.0) << "line " << edge.line;
    if (lambda_min < 2e-9) ++nearly_singular;  // the next smallest is 6.3e-9
    smallest = std::min(smallest, lambda_min);
  }
  EXPECT_EQ(nearly_singular, 3);
  EXPECT_NEAR(smallest, 1.5e-9, 0.1e-9);
  EXPECT_NO_THROW(makeBetweenFactors(graph.edges));
}

TEST(G2oSharedData, EveryBenchmarkFileReads) {
  LCL_SKIP_UNLESS_SHARED_FILE(sharedGraph(""));
  for (const char* name : {"sphere2500.g2o", "torus3D.g2o", "smallGrid3D.g2o", "tinyGrid3D.g2o",
                           "sphere_bignoise_vertex3.g2o", "pose3example.g2o"}) {
    const std::string path = sharedGraph(name);
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << "shared data file " << path << " is missing";
      continue;
    }
    SCOPED_TRACE(name);
    const G2oGraph graph = readG2o(path);
    EXPECT_EQ(graph.values.size(), graph.vertex_order.size());
    EXPECT_GT(graph.edges.size(), 0u);
  }
}

TEST(G2oBundledData, DemoGraphsRead) {
  const std::string dir = std::string(LCL_BUNDLED_DATA_DIR) + "/posegraph/";
  const G2oGraph sphere = readG2o(dir + "sphere2500.g2o");
  EXPECT_EQ(sphere.values.size(), 2500u);
  EXPECT_EQ(sphere.edges.size(), 4949u);
  EXPECT_EQ(sphere.vertex_order.front(), Key(0));
  const G2oGraph example = readG2o(dir + "pose3example.g2o");
  EXPECT_EQ(example.values.size(), 5u);
  EXPECT_EQ(example.edges.size(), 6u);
}

}  // namespace
}  // namespace lcl::io
