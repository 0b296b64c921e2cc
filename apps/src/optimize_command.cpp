// `lcl optimize`: pose-graph optimization of a g2o file.
//
//   1. read the graph (optionally repairing indefinite information matrices);
//   2. anchor the first vertex (smallest id) with a tight prior at its initial pose (gauge);
//   3. initialize: the file's vertices (chained odometry) or chordal relaxation;
//   4. solve with Gauss-Newton, Levenberg-Marquardt or Ceres, or (--incremental) replay the
//      graph through the IncrementalSmoother one vertex at a time, as iSAM2 benchmarks do;
//   5. report on stdout, then write the optional g2o and JSON outputs, both or neither.
// A solve or replay longer than a second prints progress lines on stderr, at most one a second.
//
// Errors are the edges-only objective 0.5 * sum of squared whitened residuals, the anchor
// excluded (it is reported separately as anchor_error); docs/g2o.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <ostream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/chordal_initialization.hpp"
#include "lcl/backend/gauss_newton.hpp"
#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/eval/error_stats.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/g2o.hpp"
#include "lcl/io/output_files.hpp"

namespace lcl::apps {
namespace {

/// Sigma (rad and m) of the prior that fixes the first vertex.
constexpr double kAnchorSigma = 1e-3;

struct OptimizeOptions {
  std::string input;
  std::string output;  // optimized g2o; empty = not written
  std::string json;    // summary; empty = not written
  std::string solver = "lm";
  std::string init = "odometry";
  bool repair_information = false;
  bool incremental = false;  // replay through the IncrementalSmoother instead of a batch solve
  int max_iterations = 0;    // 0 = the solver's default
  int relinearize_skip = 1;  // --incremental: IncrementalSmootherParams::relinearize_skip
  int settle = 0;            // --incremental: relinearizeAll() steps after the last vertex, at most
};

/// The graph as read, and the factor graphs built from it.
struct PoseGraphProblem {
  io::G2oGraph g2o;
  backend::FactorGraph edges;  // one BetweenFactor per g2o edge
  backend::FactorGraph graph;  // edges plus the anchor prior
  Key anchor;
  FactorPtr anchor_prior;
};

struct OptimizeReport {
  /// Batch: the solver's result. --incremental: the replay's values, with updates as
  /// `iterations` and their summed time as `solve_time_s`.
  backend::OptimizationResult result;
  double input_error = 0.0;    // edges at the file's vertices
  double initial_error = 0.0;  // edges at the solver's starting point
  double final_error = 0.0;    // edges at the result
  double anchor_error = 0.0;   // the anchor prior at the result
  double init_time_s = 0.0;
  std::vector<double> update_ms;  // --incremental: time of each update
  int settle_steps = 0;           // --incremental: relinearizeAll() steps made
  bool settled = false;           // --incremental: the estimate stopped moving in them
};

backend::IncrementalSmootherParams smootherParams(const OptimizeOptions& options) {
  backend::IncrementalSmootherParams params;
  params.relinearize_skip = options.relinearize_skip;
  return params;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Throws ParseError at the first vertex (in file order) that no chain of edges links to
/// `anchor`: the one prior lcl adds cannot fix it, and every solver would fail on it later
/// without naming the line.
void requireConnectedTo(Key anchor, const io::G2oGraph& g2o, const std::string& path) {
  std::unordered_map<Key, std::size_t> position;
  for (std::size_t k = 0; k < g2o.vertex_order.size(); ++k) position[g2o.vertex_order[k]] = k;
  std::vector<std::size_t> parent(g2o.vertex_order.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto root = [&parent](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const io::G2oEdge& edge : g2o.edges) {
    parent[root(position.at(edge.from))] = root(position.at(edge.to));
  }
  const std::size_t anchor_root = root(position.at(anchor));
  for (std::size_t k = 0; k < g2o.vertex_order.size(); ++k) {
    if (root(k) == anchor_root) continue;
    throw ParseError(path, k < g2o.vertex_lines.size() ? g2o.vertex_lines[k] : 0,
                     "vertex " + std::to_string(g2o.vertex_order[k].raw()) +
                         " is not linked to vertex " + std::to_string(anchor.raw()) +
                         " (the anchor) by any chain of edges: nothing fixes its pose");
  }
}

PoseGraphProblem loadProblem(const OptimizeOptions& options) {
  io::G2oReadOptions read_options;
  read_options.repair_information = options.repair_information;
  PoseGraphProblem problem;
  problem.g2o = io::readG2o(options.input, read_options);
  if (problem.g2o.vertex_order.empty()) {
    throw InvalidArgument(options.input + ": no VERTEX_SE3:QUAT in the file");
  }
  for (FactorPtr& factor : io::makeBetweenFactors(problem.g2o.edges)) {
    problem.edges.add(factor);
    problem.graph.add(std::move(factor));
  }
  // The smallest id: the first vertex of every shared graph, and the first one a replay adds.
  problem.anchor = problem.g2o.values.keys().front();
  requireConnectedTo(problem.anchor, problem.g2o, options.input);
  problem.anchor_prior =
      std::make_shared<PriorFactor>(problem.anchor, problem.g2o.values.at<SE3>(problem.anchor),
                                    NoiseModel::Isotropic(6, kAnchorSigma));
  problem.graph.add(problem.anchor_prior);
  return problem;
}

Values initialGuess(const PoseGraphProblem& problem, const OptimizeOptions& options) {
  if (options.init == "chordal") {
    return backend::initializeChordal(problem.edges, problem.g2o.values, problem.anchor);
  }
  return problem.g2o.values;
}

/// Whether a progress line is due: one a second, the first a second after construction.
class ProgressClock {
 public:
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(1)) return false;
    last_ = now;
    return true;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// "lcl optimize: iteration 12, error 3.014876e+04 (8.3 s)" on stderr, at most once a second.
backend::IterationCallback iterationProgress() {
  return [clock = std::make_shared<ProgressClock>()](const backend::IterationProgress& p) {
    if (!clock->due()) return;
    std::fprintf(stderr, "lcl optimize: iteration %d, error %.6e (%.1f s)\n", p.iteration, p.error,
                 p.elapsed_s);
  };
}

template <class Params>
Params withIterations(Params params, const OptimizeOptions& options) {
  if (options.max_iterations > 0) params.max_iterations = options.max_iterations;
  params.on_iteration = iterationProgress();
  params.validate();
  return params;
}

backend::OptimizationResult solveBatch(const PoseGraphProblem& problem, const Values& initial,
                                       const OptimizeOptions& options) {
  if (options.solver == "gn") {
    return backend::optimizeGaussNewton(problem.graph, initial,
                                        withIterations(backend::GaussNewtonParams{}, options));
  }
  if (options.solver == "ceres") {
    return backend::optimizeCeres(problem.graph, initial,
                                  withIterations(backend::CeresParams{}, options));
  }
  return backend::optimizeLevenbergMarquardt(
      problem.graph, initial, withIterations(backend::LevenbergMarquardtParams{}, options));
}

OptimizeReport optimize(const PoseGraphProblem& problem, const OptimizeOptions& options) {
  OptimizeReport report;
  report.input_error = problem.edges.error(problem.g2o.values);
  const auto init_start = std::chrono::steady_clock::now();
  const Values initial = initialGuess(problem, options);
  report.init_time_s = options.init == "odometry" ? 0.0 : secondsSince(init_start);
  report.initial_error = problem.edges.error(initial);
  if (options.incremental) {
    ProgressClock clock;
    const auto start = std::chrono::steady_clock::now();
    backend::ReplayResult replay = backend::replayIncrementally(
        problem.edges.factors(), initial, {problem.anchor_prior}, smootherParams(options),
        options.settle, [&](std::size_t done, std::size_t vertices) {
          if (!clock.due()) return;
          std::fprintf(stderr, "lcl optimize: vertex %zu of %zu replayed (%.1f s)\n", done,
                       vertices, secondsSince(start));
        });
    report.result.values = std::move(replay.values);
    report.result.summary.iterations = static_cast<int>(replay.update_ms.size());
    report.result.summary.message = "replayed one update per vertex";
    report.result.summary.solve_time_s = replay.total_time_s;
    report.update_ms = std::move(replay.update_ms);
    report.settle_steps = replay.settle_updates;
    report.settled = replay.settled;
  } else {
    report.result = solveBatch(problem, initial, options);
    const backend::Summary& summary = report.result.summary;
    if (summary.termination == backend::Termination::kFailed) {
      throw Error(options.input + ": solver " + options.solver + " failed: " + summary.message);
    }
  }
  report.final_error = problem.edges.error(report.result.values);
  report.anchor_error = problem.graph.error(report.result.values) - report.final_error;
  return report;
}

void printSummary(const PoseGraphProblem& problem, const OptimizeOptions& options,
                  const OptimizeReport& report) {
  const backend::Summary& summary = report.result.summary;
  std::printf("lcl optimize: %s\n", options.input.c_str());
  std::printf("  vertices %zu, edges %zu\n", problem.g2o.values.size(), problem.g2o.edges.size());
  if (options.repair_information) {
    std::printf("  repaired information matrices: %zu\n", problem.g2o.repaired_edges);
  }
  if (options.incremental) {
    std::printf("  incremental replay, init %s (%.3f s)\n", options.init.c_str(),
                report.init_time_s);
    std::printf("  updates %d, update p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", summary.iterations,
                eval::percentile(report.update_ms, 0.5), eval::percentile(report.update_ms, 0.99),
                eval::percentile(report.update_ms, 1.0));
    if (options.settle > 0) {
      std::printf("  settle steps %d (%s)\n", report.settle_steps,
                  report.settled ? "the estimate stopped moving" : "stopped at --settle");
    }
  } else {
    std::printf("  solver %s, init %s (%.3f s)\n", options.solver.c_str(), options.init.c_str(),
                report.init_time_s);
    std::printf("  iterations %d, termination %s\n", summary.iterations,
                backend::toString(summary.termination));
  }
  std::printf("  error %.10g -> %.10g (edges only)\n", report.initial_error, report.final_error);
  std::printf("  solve time %.3f s\n", summary.solve_time_s);
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

void writeJson(const std::string& path, const PoseGraphProblem& problem,
               const OptimizeOptions& options, const OptimizeReport& report) {
  const backend::Summary& summary = report.result.summary;
  // Ordered as written; every value already JSON text.
  std::vector<std::pair<const char*, std::string>> fields = {
      {"input", jsonString(options.input)},
      {"solver", jsonString(options.incremental ? "incremental" : options.solver)},
      {"init", jsonString(options.init)},
      {"vertices", std::to_string(problem.g2o.values.size())},
      {"edges", std::to_string(problem.g2o.edges.size())},
      {"repaired_edges", std::to_string(problem.g2o.repaired_edges)},
      {"iterations", std::to_string(summary.iterations)},
      {"termination",
       jsonString(options.incremental ? "replayed" : backend::toString(summary.termination))},
      {"message", jsonString(summary.message)},
      {"input_error", jsonNumber(report.input_error)},
      {"initial_error", jsonNumber(report.initial_error)},
      {"final_error", jsonNumber(report.final_error)},
      {"anchor_error", jsonNumber(report.anchor_error)},
      {"init_time_s", jsonNumber(report.init_time_s)},
      {"solve_time_s", jsonNumber(summary.solve_time_s)},
  };
  if (options.incremental) {
    fields.insert(fields.end(),
                  {{"relinearize_skip", std::to_string(options.relinearize_skip)},
                   {"total_time_s", jsonNumber(summary.solve_time_s)},
                   {"update_ms_p50", jsonNumber(eval::percentile(report.update_ms, 0.5))},
                   {"update_ms_p99", jsonNumber(eval::percentile(report.update_ms, 0.99))},
                   {"update_ms_max", jsonNumber(eval::percentile(report.update_ms, 1.0))},
                   {"settle_steps", std::to_string(report.settle_steps)},
                   {"settled", report.settled ? "true" : "false"}});
  }
  io::writeFileAtomically(path, [&](std::ostream& out) {
    out << "{\n";
    for (std::size_t i = 0; i < fields.size(); ++i) {
      out << "  \"" << fields[i].first << "\": " << fields[i].second
          << (i + 1 < fields.size() ? ",\n" : "\n");
    }
    out << "}\n";
  });
}

void runOptimize(const OptimizeOptions& options) {
  for (const std::string& path : {options.output, options.json}) {
    if (!path.empty()) io::checkOutputPath(path);  // before the solve, not after it
  }
  if (!options.output.empty() && !options.json.empty() &&
      io::sameOutputFile(options.output, options.json)) {
    throw InvalidArgument("'" + options.json + "' is given for both --output and --json");
  }
  const PoseGraphProblem problem = loadProblem(options);
  const OptimizeReport report = optimize(problem, options);
  printSummary(problem, options, report);
  io::OutputFiles outputs;  // both files or neither
  if (!options.output.empty()) {
    outputs.write(options.output, [&](const std::string& path) {
      io::writeG2o(path, report.result.values, problem.g2o.edges);
    });
  }
  if (!options.json.empty()) {
    outputs.write(options.json,
                  [&](const std::string& path) { writeJson(path, problem, options, report); });
  }
  outputs.commit();
}

}  // namespace

void addOptimizeCommand(CLI::App& app) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* command = app.add_subcommand("optimize", "Pose-graph optimization of a g2o file");
  command->add_option("--input", options->input, "g2o file (VERTEX_SE3:QUAT / EDGE_SE3:QUAT)")
      ->required();
  command->add_option("--output", options->output, "write the optimized graph here (g2o)")
      ->check(nonEmptyPath());
  CLI::Option* solver = command->add_option("--solver", options->solver, "gn, lm or ceres")
                            ->check(CLI::IsMember({"gn", "lm", "ceres"}))
                            ->capture_default_str();
  command->add_option("--json", options->json, "write a JSON summary here")->check(nonEmptyPath());
  command->add_option("--init", options->init, "initial guess: odometry (the file's) or chordal")
      ->check(CLI::IsMember({"odometry", "chordal"}))
      ->capture_default_str();
  CLI::Option* incremental =
      command->add_flag("--incremental", options->incremental,
                        "replay one IncrementalSmoother update per vertex (iSAM2 benchmark style)");
  command->add_flag("--repair-information", options->repair_information,
                    "raise eigenvalues below 1e-6 x the largest instead of rejecting the edge");
  CLI::Option* max_iterations = command
                                    ->add_option("--max-iterations", options->max_iterations,
                                                 "iteration budget (default: the solver's)")
                                    ->check(positiveInteger());
  CLI::Option* relinearize_skip =
      command
          ->add_option("--relinearize-skip", options->relinearize_skip,
                       "--incremental: check relinearization every k-th update (iSAM2's "
                       "relinearizeSkip)")
          ->check(positiveInteger())
          ->capture_default_str();
  relinearize_skip->needs(incremental);
  command
      ->add_option("--settle", options->settle,
                   "--incremental: after the last vertex, up to N relinearizations of the whole "
                   "graph (Gauss-Newton steps, in total_time_s) until the estimate stops moving: "
                   "the batch optimum (default 0, as the iSAM2 benchmarks)")
      ->check(CLI::NonNegativeNumber)
      ->needs(incremental);
  incremental->excludes(solver)->excludes(max_iterations);
  command->callback([options] { runOptimize(*options); });
}

}  // namespace lcl::apps
