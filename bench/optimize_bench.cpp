// Batch pose-graph benchmark: for each g2o file, lcl's Levenberg-Marquardt from the file's
// vertices, the same LM after chordal initialization, and Ceres through lcl's adapter (the
// same factors, residuals and Jacobians), each `--repeat` times in this one run. Prints a
// markdown table with best and median wall time and the ratios to Ceres (same run) and to
// GTSAM's figures from peers.md (peer_figures.hpp).
//
//   optimize_bench [--repeat N] [--repair FILE]... FILE...
//
// Files given with --repair are read with repaired information (G2oReadOptions). Errors are
// the edges-only objective 0.5 * sum of squared whitened residuals, as `lcl optimize` reports.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/chordal_initialization.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/io/g2o.hpp"
#include "peer_figures.hpp"

namespace lcl::bench {
namespace {

struct Dataset {
  std::string path;
  bool repair = false;
};

struct Problem {
  std::string name;
  io::G2oGraph g2o;
  backend::FactorGraph edges;
  backend::FactorGraph graph;  // edges plus the anchor prior
  Key anchor;
  double read_time_s = 0.0;
};

struct Run {
  int iterations = 0;
  double final_error = 0.0;
  double time_s = 0.0;  // init (chordal) + solve
  std::string termination;
};

struct Row {
  std::string dataset;
  std::string method;  // "lm", "chordal+lm", "ceres"
  std::vector<Run> runs;
  double best() const {
    double best = runs.front().time_s;
    for (const Run& run : runs) best = std::min(best, run.time_s);
    return best;
  }
  double median() const {
    std::vector<double> times;
    for (const Run& run : runs) times.push_back(run.time_s);
    std::sort(times.begin(), times.end());
    const std::size_t n = times.size();
    return n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
  }
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Problem loadProblem(const Dataset& dataset) {
  Problem problem;
  problem.name = std::filesystem::path(dataset.path).stem().string();
  io::G2oReadOptions options;
  options.repair_information = dataset.repair;
  const auto start = std::chrono::steady_clock::now();
  problem.g2o = io::readG2o(dataset.path, options);
  problem.read_time_s = secondsSince(start);
  for (const FactorPtr& factor : io::makeBetweenFactors(problem.g2o.edges)) {
    problem.edges.add(factor);
    problem.graph.add(factor);
  }
  problem.anchor = problem.g2o.vertex_order.front();
  problem.graph.emplace<PriorFactor>(problem.anchor, problem.g2o.values.at<SE3>(problem.anchor),
                                     NoiseModel::Isotropic(6, 1e-3));
  return problem;
}

Run runOnce(const Problem& problem, const std::string& method) {
  Values initial = problem.g2o.values;
  const auto start = std::chrono::steady_clock::now();
  double init_time_s = 0.0;
  if (method == "chordal+lm") {
    initial = backend::initializeChordal(problem.edges, problem.g2o.values, problem.anchor);
    init_time_s = secondsSince(start);
  }
  const backend::OptimizationResult result =
      method == "ceres" ? backend::optimizeCeres(problem.graph, initial)
                        : backend::optimizeLevenbergMarquardt(problem.graph, initial);
  Run run;
  run.iterations = result.summary.iterations;
  run.final_error = problem.edges.error(result.values);
  run.time_s = init_time_s + result.summary.solve_time_s;
  run.termination = backend::toString(result.summary.termination);
  return run;
}

std::string gtsamCell(const PeerFigure* figure) {
  if (!figure) return "–";
  char buffer[160];
  if (figure->time_min_s == figure->time_max_s) {
    std::snprintf(buffer, sizeof(buffer), "%.2f s, %d it, err %.10g", figure->time_min_s,
                  figure->iterations, figure->error);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.2f–%.2f s, %d it, err %.10g", figure->time_min_s,
                  figure->time_max_s, figure->iterations, figure->error);
  }
  std::string cell = buffer;
  if (figure->note[0] != '\0') cell += std::string(" (") + figure->note + ")";
  return cell;
}

void printTable(const std::vector<Row>& rows) {
  std::printf(
      "| dataset | solver | iterations | final error | termination | best (s) | median (s) | "
      "median / Ceres | GTSAM (peers.md) | median / GTSAM |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Row& row : rows) {
    const Row* ceres = nullptr;
    for (const Row& other : rows) {
      if (other.dataset == row.dataset && other.method == "ceres") ceres = &other;
    }
    const PeerFigure* gtsam =
        row.method == "ceres" ? nullptr : findGtsamFigure(row.dataset, row.method);
    const Run& last = row.runs.back();
    const std::string solver = row.method == "ceres" ? "Ceres (lcl adapter)" : "lcl " + row.method;
    std::printf("| %s | %s | %d | %.10g | %s | %.3f | %.3f | ", row.dataset.c_str(), solver.c_str(),
                last.iterations, last.final_error, last.termination.c_str(), row.best(),
                row.median());
    if (ceres) {
      std::printf("%.2f | ", row.median() / ceres->median());
    } else {
      std::printf("– | ");
    }
    std::printf("%s | ", gtsamCell(gtsam).c_str());
    if (gtsam) {
      std::printf("%.2f |\n", row.median() / (0.5 * (gtsam->time_min_s + gtsam->time_max_s)));
    } else {
      std::printf("– |\n");
    }
  }
}

int run(int argc, char** argv) {
  int repeat = 3;
  std::vector<Dataset> datasets;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--repair" && i + 1 < argc) {
      datasets.push_back({argv[++i], true});
    } else {
      datasets.push_back({arg, false});
    }
  }
  if (datasets.empty()) {
    std::fprintf(stderr, "usage: optimize_bench [--repeat N] [--repair FILE]... FILE...\n");
    return 2;
  }

  std::vector<Row> rows;
  for (const Dataset& dataset : datasets) {
    const Problem problem = loadProblem(dataset);
    std::fprintf(stderr, "%s: %zu vertices, %zu edges, %zu repaired, read in %.4f s\n",
                 problem.name.c_str(), problem.g2o.values.size(), problem.g2o.edges.size(),
                 problem.g2o.repaired_edges, problem.read_time_s);
    for (const char* method : {"lm", "chordal+lm", "ceres"}) {
      Row row{problem.name, method, {}};
      for (int k = 0; k < repeat; ++k) {
        row.runs.push_back(runOnce(problem, method));
        std::fprintf(stderr, "  %s run %d: %.3f s, %d it, err %.10g\n", method, k + 1,
                     row.runs.back().time_s, row.runs.back().iterations,
                     row.runs.back().final_error);
      }
      rows.push_back(std::move(row));
    }
  }
  printTable(rows);
  return 0;
}

}  // namespace
}  // namespace lcl::bench

int main(int argc, char** argv) {
  try {
    return lcl::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "optimize_bench: error: %s\n", e.what());
    return 1;
  }
}
