// Incremental smoother benchmark: g2o replays (iSAM2-style, one update per vertex) against the
// batch LM optimum, and a long synthetic chain (odometry every frame, a prior every 10 frames,
// a loop closure every 1000 frames). Prints markdown tables.
//
//   incremental_bench [--data DIR] [--chain N (0: none)] [--skip-g2o] [--only GRAPH] [--skip K]
//                     [--natural | --colamd | --metis (default: the cheaper of the two)]
//                     [--fill-growth G]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "lcl/backend/incremental_smoother.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/prior_factor.hpp"
#include "lcl/io/g2o.hpp"

namespace {

using namespace lcl;
using namespace lcl::backend;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

long residentKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

IncrementalSmootherParams g_params;

void replayG2o(const std::string& path, const std::string& name) {
  std::ifstream probe(path);
  if (!probe) {
    std::printf("| %s | missing: %s | | | | | |\n", name.c_str(), path.c_str());
    return;
  }
  const io::G2oGraph g2o = io::readG2o(path);
  std::vector<FactorPtr> factors;
  FactorGraph graph;
  for (const io::G2oEdge& e : g2o.edges) {
    factors.push_back(std::make_shared<BetweenFactor>(e.from, e.to, e.T_from_to,
                                                      NoiseModel::FromInformation(e.information)));
  }
  const Key first = g2o.values.keys().front();
  const FactorPtr anchor = std::make_shared<PriorFactor>(first, g2o.values.at<SE3>(first),
                                                         NoiseModel::Isotropic(6, 1e-6));
  // The objective compared is that of the edges (the anchor sits at its optimum, error ~0).
  for (const FactorPtr& f : factors) graph.add(f);
  const ReplayResult replay = replayIncrementally(factors, g2o.values, {anchor}, g_params);
  std::printf("| %s | %zu / %zu | %.3f | %.2f / %.2f / %.2f | %.6g |\n", name.c_str(),
              g2o.values.size(), factors.size(), replay.total_time_s,
              percentile(replay.update_ms, 0.5), percentile(replay.update_ms, 0.99),
              *std::max_element(replay.update_ms.begin(), replay.update_ms.end()),
              graph.error(replay.values));
  std::fflush(stdout);
}

void chain(int n) {
  const NoiseModel odo =
      NoiseModel::Diagonal((Vector6() << 0.002, 0.002, 0.002, 0.02, 0.02, 0.02).finished());
  const NoiseModel prior =
      NoiseModel::Diagonal((Vector6() << 0.05, 0.05, 0.05, 1, 1, 1).finished());
  const SE3 step(SO3::Exp(Vector3(0, 0, 0.01)), Vector3(1, 0, 0));
  auto truth = [&](int i) { return SE3::Exp(step.Log() * static_cast<double>(i)); };
  IncrementalSmoother smoother(g_params);
  std::vector<double> ms;
  ms.reserve(n);
  const long rss0 = residentKb();
  const SE3 drift = SE3::Exp((Vector6() << 1e-4, 0, 2e-4, 0.003, 0.001, 0).finished());
  SE3 odom_pose;
  for (int i = 0; i < n; ++i) {
    std::vector<FactorPtr> factors;
    Values values;
    if (i == 0) {
      factors.push_back(
          std::make_shared<PriorFactor>(Key(0), SE3(), NoiseModel::Isotropic(6, 1e-3)));
      values.insert(Key(0), SE3());
    } else {
      const SE3 meas = step * drift;  // biased odometry: the estimate needs the priors
      factors.push_back(std::make_shared<BetweenFactor>(Key(i - 1), Key(i), meas, odo));
      values.insert(Key(i), smoother.estimate<SE3>(Key(i - 1)) * meas);
      if (i % 10 == 0) factors.push_back(std::make_shared<PriorFactor>(Key(i), truth(i), prior));
      if (i % 1000 == 0) {
        factors.push_back(std::make_shared<BetweenFactor>(Key(i - 1000), Key(i),
                                                          truth(i - 1000).between(truth(i)), odo));
      }
    }
    ms.push_back(smoother.update(factors, values).time_s * 1e3);
  }
  const long rss1 = residentKb();
  const std::size_t tenth = ms.size() / 10;
  const std::vector<double> head(ms.begin(), ms.begin() + tenth);
  const std::vector<double> tail(ms.end() - tenth, ms.end());
  double total = 0;
  for (double t : ms) total += t;
  std::printf("| %d | %.3f | %.4f | %.4f | %.4f / %.4f | %.3f | %.2f | %.0f |\n", n, total / 1e3,
              percentile(ms, 0.5), percentile(ms, 0.99), percentile(head, 0.5),
              percentile(tail, 0.5), *std::max_element(ms.begin(), ms.end()),
              static_cast<double>(smoother.numFactorBlocks()) / n,
              1024.0 * static_cast<double>(rss1 - rss0) / n);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data";
  int n = 100000;
  bool g2o = true;
  std::string only;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--data") && a + 1 < argc) data = argv[++a];
    if (!std::strcmp(argv[a], "--chain") && a + 1 < argc) n = std::stoi(argv[++a]);
    if (!std::strcmp(argv[a], "--skip-g2o")) g2o = false;
    if (!std::strcmp(argv[a], "--only") && a + 1 < argc) only = argv[++a];
    if (!std::strcmp(argv[a], "--natural")) {
      g_params.reordering = IncrementalSmootherParams::Reordering::kNatural;
    }
    if (!std::strcmp(argv[a], "--colamd")) {
      g_params.reordering = IncrementalSmootherParams::Reordering::kConstrainedColamd;
    }
    if (!std::strcmp(argv[a], "--metis")) {
      g_params.reordering = IncrementalSmootherParams::Reordering::kConstrainedMetis;
    }
    if (!std::strcmp(argv[a], "--skip") && a + 1 < argc)
      g_params.relinearize_skip = std::stoi(argv[++a]);
    if (!std::strcmp(argv[a], "--fill-growth") && a + 1 < argc)
      g_params.fill_growth_for_reorder = std::stod(argv[++a]);
  }
  if (n < 0) {
    std::fprintf(stderr, "incremental_bench: --chain must be >= 0 (0: no chain), got %d\n", n);
    return 2;
  }
  if (g2o) {
    std::printf(
        "| dataset | vertices / edges | replay total (s) | update p50 / p99 / max (ms) | final "
        "error |\n");
    std::printf("| --- | --- | --- | --- | --- |\n");
    for (const char* name : {"parking-garage", "sphere2500", "torus3D"}) {
      if (only.empty() || only == name) replayG2o(data + "/posegraph/" + name + ".g2o", name);
    }
  }
  if (n == 0) return 0;
  std::printf(
      "\n| chain poses | total (s) | update p50 (ms) | p99 (ms) | p50 first / last 10 %% (ms) | "
      "max (ms) | L blocks / pose | RSS bytes / pose |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  chain(n);
  return 0;
}
