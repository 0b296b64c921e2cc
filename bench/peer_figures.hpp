#pragma once
// GTSAM's batch figures for the standard pose graphs, copied from /work/shared/docs/peers.md
// ("Peer figures on this machine kind": GTSAM 4.3a0 Release, 2-core AMD EPYC, Debian 12,
// three runs each, first pose anchored; err = 0.5 * sum of squared whitened residuals).
// Measured in other runs than ours: compare ratios, and against Ceres measured in the same run.

#include <string>
#include <vector>

namespace lcl::bench {

struct PeerFigure {
  const char* dataset;  // file stem
  const char* method;   // "lm" (from the file's vertices) or "chordal+lm"
  double time_min_s;    // the range peers.md gives (equal when it gives one number)
  double time_max_s;
  int iterations;
  double error;
  const char* note;
};

inline const std::vector<PeerFigure>& gtsamFigures() {
  static const std::vector<PeerFigure> figures = {
      {"sphere2500", "lm", 0.59, 0.83, 5, 675.7425, ""},
      {"parking-garage", "lm", 0.20, 0.23, 6, 0.634193, ""},
      {"torus3D", "lm", 13.6, 14.4, 48, 29981.32, ""},
      {"cubicle", "lm", 14.0, 14.0, 42, 1374.674, "repaired graph"},
      {"sphere2500", "chordal+lm", 0.64, 0.64, 3, 675.742, "init + solve"},
      {"torus3D", "chordal+lm", 1.85, 1.85, 3, 12119.5, "init + solve"},
      {"cubicle", "chordal+lm", 1.72, 1.72, 4, 1374.66, "init + solve"},
  };
  return figures;
}

inline const PeerFigure* findGtsamFigure(const std::string& dataset, const std::string& method) {
  for (const PeerFigure& figure : gtsamFigures()) {
    if (dataset == figure.dataset && method == figure.method) return &figure;
  }
  return nullptr;
}

}  // namespace lcl::bench
