// `lcl optimize` end to end, through the real binary: exit codes, the one-line error contract,
// atomic outputs and the JSON summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "flat_json.hpp"
#include "lcl/io/g2o.hpp"
#include "run_cli.hpp"

namespace lcl::apps {
namespace {

using io::testing::TempDir;
using testing::runLcl;

const std::string kPose3Example = std::string(LCL_BUNDLED_DATA_DIR) + "/posegraph/pose3example.g2o";

const char* const kTwoVertices =
    "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1.1 0 0 0 0 0 1\n";

std::string edgeLine(const std::string& info) {
  return "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 " + info + "\n";
}

std::size_t lineCount(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

void expectOneErrorLine(const testing::CliRun& run, const std::string& prefix) {
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(lineCount(run.err), 1u) << run.err;
  EXPECT_EQ(run.err.rfind("lcl: error: " + prefix, 0), 0u) << run.err;
}

TEST(OptimizeCommand, MalformedInputFailsWithOneLineAndWritesNothing) {
  const TempDir dir;
  const std::string input =
      dir.write("bad.g2o", std::string(kTwoVertices) + "EDGE_SE3:QUAT 0 1 1 0 0 nan 0 0 1\n");
  const std::string output = dir.file("out.g2o");
  const std::string json = dir.file("out.json");
  const testing::CliRun run =
      runLcl(dir, {"optimize", "--input", input, "--output", output, "--json", json});
  expectOneErrorLine(run, input + ":3: ");
  EXPECT_NE(run.err.find("truncated line"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(output));
  EXPECT_FALSE(std::filesystem::exists(json));
  EXPECT_FALSE(std::filesystem::exists(output + ".tmp"));
}

TEST(OptimizeCommand, MissingInputFailsWithOneLine) {
  const TempDir dir;
  const std::string input = dir.file("absent.g2o");
  expectOneErrorLine(runLcl(dir, {"optimize", "--input", input}), "cannot open '" + input + "'");
}

TEST(OptimizeCommand, IndefiniteInformationNeedsRepair) {
  const TempDir dir;
  const std::string input =
      dir.write("indefinite.g2o",
                std::string(kTwoVertices) + edgeLine("1 0 0 0 0 0 1 0 0 0 0 -1 0 0 0 1 0 0 1 0 1"));
  const std::string json = dir.file("s.json");
  const testing::CliRun rejected = runLcl(dir, {"optimize", "--input", input, "--json", json});
  expectOneErrorLine(rejected, input + ":3: information matrix is not positive definite");
  EXPECT_FALSE(std::filesystem::exists(json));

  const testing::CliRun repaired =
      runLcl(dir, {"optimize", "--input", input, "--json", json, "--repair-information"});
  ASSERT_EQ(repaired.exit_code, 0) << repaired.err;
  EXPECT_NE(repaired.out.find("repaired information matrices: 1"), std::string::npos)
      << repaired.out;
  const auto summary = testing::FlatJsonParser(io::testing::readText(json)).parse();
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->at("repaired_edges"), "1");
}

TEST(OptimizeCommand, AVertexNoEdgeLinksToTheAnchorIsNamedBeforeAnySolve) {
  const TempDir dir;
  const std::string input =
      dir.write("island.g2o", std::string(kTwoVertices) + "VERTEX_SE3:QUAT 9 5 0 0 0 0 0 1\n" +
                                  edgeLine("1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1"));
  for (const bool incremental : {false, true}) {
    std::vector<std::string> args = {"optimize", "--input", input};
    if (incremental) args.push_back("--incremental");
    expectOneErrorLine(runLcl(dir, args),
                       input + ":3: vertex 9 is not linked to vertex 0 (the anchor)");
  }
}

TEST(LclCommand, AnUnknownCommandIsNamedWithTheKnownOnes) {
  const TempDir dir;
  const testing::CliRun run = runLcl(dir, {"optimise", "--input", kPose3Example});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "lcl: error: unknown command 'optimise' (the commands: optimize, fuse, eval, synth; "
            "--help lists them)\n");
}

TEST(OptimizeCommand, UnknownSolverIsRejected) {
  const TempDir dir;
  const testing::CliRun run =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--solver", "sgd"});
  expectOneErrorLine(run, "");
  EXPECT_NE(run.err.find("--solver"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("sgd"), std::string::npos) << run.err;
}

TEST(OptimizeCommand, AnOutputThatCannotBeWrittenFailsBeforeTheSolve) {
  const TempDir dir;
  const std::string missing_dir = dir.file("no_such_dir/out.g2o");
  const testing::CliRun unwritable =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--output", missing_dir});
  expectOneErrorLine(unwritable, "cannot write '" + missing_dir + "'");
  EXPECT_TRUE(unwritable.out.empty()) << "solved first:\n" << unwritable.out;
  const testing::CliRun into_a_directory =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--json", dir.file("")});
  expectOneErrorLine(into_a_directory, "cannot write '" + dir.file("") + "': a directory");
  const testing::CliRun empty = runLcl(dir, {"optimize", "--input", kPose3Example, "--json", ""});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("--json: must be a path, got ''"), std::string::npos) << empty.err;
  // One file for both outputs, however it is spelled.
  const std::string both = dir.file("both.out");
  const std::string spelled_otherwise = dir.file("./both.out");
  const testing::CliRun twice = runLcl(
      dir, {"optimize", "--input", kPose3Example, "--output", both, "--json", spelled_otherwise});
  expectOneErrorLine(twice, "'" + spelled_otherwise + "' is given for both --output and --json");
  EXPECT_TRUE(twice.out.empty()) << "solved first:\n" << twice.out;
  EXPECT_FALSE(std::filesystem::exists(both));
  // Both into standard output is fine: one after the other.
  const testing::CliRun to_stdout = runLcl(dir, {"optimize", "--input", kPose3Example, "--output",
                                                 "/dev/stdout", "--json", "/dev/stdout"});
  EXPECT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_NE(to_stdout.out.find("VERTEX_SE3:QUAT"), std::string::npos) << to_stdout.out;
  EXPECT_NE(to_stdout.out.find("\"final_error\""), std::string::npos) << to_stdout.out;
}

struct SolverCase {
  const char* solver;
  const char* init;
};

class OptimizeSolvers : public ::testing::TestWithParam<SolverCase> {};

TEST_P(OptimizeSolvers, WritesJsonSummaryAndOptimizedGraph) {
  const SolverCase& c = GetParam();
  const TempDir dir;
  const std::string output = dir.file("out.g2o");
  const std::string json = dir.file("summary.json");
  const testing::CliRun run =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--solver", c.solver, "--init", c.init,
                   "--output", output, "--json", json});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  EXPECT_NE(run.out.find("vertices 5, edges 6"), std::string::npos) << run.out;

  const std::string text = io::testing::readText(json);
  const auto summary = testing::FlatJsonParser(text).parse();
  ASSERT_TRUE(summary.has_value()) << "not valid flat JSON:\n" << text;
  for (const char* field :
       {"initial_error", "final_error", "iterations", "solve_time_s", "termination", "init_time_s",
        "solver", "vertices", "edges", "repaired_edges"}) {
    EXPECT_EQ(summary->count(field), 1u) << field;
  }
  EXPECT_EQ(summary->at("solver"), c.solver);
  EXPECT_EQ(summary->at("vertices"), "5");
  EXPECT_EQ(summary->at("edges"), "6");
  EXPECT_EQ(summary->at("repaired_edges"), "0");
  EXPECT_NE(summary->at("termination"), "failed");
  const double initial_error = std::stod(summary->at("initial_error"));
  const double final_error = std::stod(summary->at("final_error"));
  EXPECT_LT(final_error, initial_error);
  EXPECT_GE(std::stoi(summary->at("iterations")), 1);
  // The anchor sits on the gauge freedom: at the optimum it costs (almost) nothing.
  EXPECT_LT(std::stod(summary->at("anchor_error")), 1e-6 * std::max(final_error, 1e-3));

  // The written graph holds the optimized poses: its edges' error there is the final error.
  const io::G2oGraph optimized = io::readG2o(output);
  EXPECT_EQ(optimized.values.size(), 5u);
  EXPECT_EQ(optimized.edges.size(), 6u);
  double written_error = 0.0;
  for (const FactorPtr& factor : io::makeBetweenFactors(optimized.edges)) {
    written_error += factor->error(optimized.values);
  }
  EXPECT_NEAR(written_error, final_error, 1e-9 * std::max(1.0, final_error));
  EXPECT_FALSE(std::filesystem::exists(output + ".tmp"));
  EXPECT_FALSE(std::filesystem::exists(json + ".tmp"));
}

INSTANTIATE_TEST_SUITE_P(
    EverySolver, OptimizeSolvers,
    ::testing::Values(SolverCase{"gn", "odometry"}, SolverCase{"lm", "odometry"},
                      SolverCase{"ceres", "odometry"}, SolverCase{"lm", "chordal"}),
    [](const ::testing::TestParamInfo<SolverCase>& param_info) {
      return std::string(param_info.param.solver) + "_" + param_info.param.init;
    });

TEST(OptimizeCommand, AllSolversReachTheSameOptimum) {
  const TempDir dir;
  std::vector<double> errors;
  for (const char* solver : {"gn", "lm", "ceres"}) {
    const std::string json = dir.file(std::string(solver) + ".json");
    const testing::CliRun run =
        runLcl(dir, {"optimize", "--input", kPose3Example, "--solver", solver, "--json", json});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto summary = testing::FlatJsonParser(io::testing::readText(json)).parse();
    ASSERT_TRUE(summary.has_value());
    errors.push_back(std::stod(summary->at("final_error")));
  }
  // Within the stopping tolerances (relative decrease 1e-5 for lcl, 1e-6 for Ceres).
  EXPECT_NEAR(errors[0], errors[1], 1e-5 * errors[1]);
  EXPECT_NEAR(errors[2], errors[1], 1e-5 * errors[1]);
}

TEST(OptimizeCommand, IncrementalReplayReachesTheBatchOptimum) {
  const TempDir dir;
  auto run = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {"optimize",     "--input",  kPose3Example,          "--json",
                                     dir.file(name), "--output", dir.file(name + ".g2o")};
    args.insert(args.end(), extra.begin(), extra.end());
    const testing::CliRun result = runLcl(dir, args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    auto summary = testing::FlatJsonParser(io::testing::readText(dir.file(name))).parse();
    EXPECT_TRUE(summary.has_value());
    return summary.value_or(testing::FlatJson{});
  };
  const testing::FlatJson batch = run({}, "batch.json");
  const testing::FlatJson replay = run({"--incremental"}, "replay.json");
  ASSERT_FALSE(replay.empty());
  EXPECT_EQ(replay.at("solver"), "incremental");
  EXPECT_EQ(replay.at("termination"), "replayed");
  EXPECT_EQ(replay.at("iterations"), "5");  // one update per vertex
  for (const char* field : {"total_time_s", "update_ms_p50", "update_ms_p99", "update_ms_max"}) {
    ASSERT_EQ(replay.count(field), 1u) << field;
    EXPECT_TRUE(std::isfinite(std::stod(replay.at(field)))) << field;
  }
  // Variables whose linearization point is within the relinearization threshold (0.1) of the
  // estimate are not relinearized, which leaves this small, badly initialized graph 1.3 % above
  // the batch optimum (the shared graphs end within 0.01 %: docs/benchmarks.md).
  const double batch_error = std::stod(batch.at("final_error"));
  EXPECT_NEAR(std::stod(replay.at("final_error")), batch_error, 0.02 * batch_error);
  EXPECT_EQ(io::readG2o(dir.file("replay.json.g2o")).values.size(), 5u);
  EXPECT_EQ(replay.at("relinearize_skip"), "1");

  // Relinearizing less often leaves the last updates' variables where they were linearized:
  // 2.6 % above the optimum on this graph (the shared graphs: docs/benchmarks.md).
  const testing::FlatJson skip = run({"--incremental", "--relinearize-skip", "2"}, "skip.json");
  ASSERT_FALSE(skip.empty());
  EXPECT_EQ(skip.at("relinearize_skip"), "2");
  EXPECT_NEAR(std::stod(skip.at("final_error")), batch_error, 0.05 * batch_error);
  const testing::CliRun batch_with_skip =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--relinearize-skip", "10"});
  EXPECT_NE(batch_with_skip.exit_code, 0) << "--relinearize-skip needs --incremental";

  // Settle steps (relinearizations of the whole graph) take the replay to the batch optimum:
  // Gauss-Newton converges linearly on this graph's large residuals, so 40 steps.
  const testing::FlatJson settled = run({"--incremental", "--settle", "40"}, "settled.json");
  ASSERT_FALSE(settled.empty());
  EXPECT_EQ(settled.at("settle_steps"), "40");
  EXPECT_NEAR(std::stod(settled.at("final_error")), batch_error, 1e-5 * batch_error);
  EXPECT_EQ(replay.at("settle_steps"), "0");
  const testing::CliRun batch_with_settle =
      runLcl(dir, {"optimize", "--input", kPose3Example, "--settle", "3"});
  EXPECT_EQ(batch_with_settle.exit_code, 2) << "--settle needs --incremental";
}

}  // namespace
}  // namespace lcl::apps
