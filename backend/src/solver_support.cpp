#include "solver_support.hpp"

#include <cmath>
#include <string>

#include "lcl/core/exceptions.hpp"

namespace lcl::backend::internal {

double checkedError(const FactorGraph& graph, const Values& values) {
  double total = 0.0;
  for (std::size_t f = 0; f < graph.size(); ++f) {
    const double e = graph[f]->error(values);
    if (!std::isfinite(e)) {
      std::string names;
      for (Key key : graph[f]->keys()) names += " " + key.toString();
      throw NumericalError("factor " + std::to_string(f) + " on" + names +
                           ": error is not finite (" + std::to_string(e) + ")");
    }
    total += e;
  }
  return total;
}

void throwIndeterminant(const NormalEquations& system, int column) {
  const VariableSlot& slot = system.variableOfColumn(column);
  throw IndeterminantSystem("indeterminant linear system: variable " + slot.key.toString() +
                            " (tangent component " + std::to_string(column - slot.offset) +
                            ") is not constrained; did you forget a prior? (Or the system is "
                            "numerically singular at these values: a prior or measurement "
                            "very far from them, e.g. 1e6 m; start closer.)");
}

bool startSolve(const FactorGraph& graph, const Values& initial, const NormalEquations& system,
                OptimizationResult& result) {
  result.values = initial;
  result.summary = Summary{};
  const double error = checkedError(graph, result.values);
  result.summary.initial_error = error;
  result.summary.final_error = error;
  if (system.dim() > 0) return true;
  result.summary.termination = Termination::kConverged;
  result.summary.message = "no variables";
  return false;
}

bool hasConverged(double old_error, double new_error, double relative_tol, double absolute_tol) {
  if (new_error <= absolute_tol) return true;
  const double decrease = old_error - new_error;
  if (decrease < 0.0) return false;
  return decrease <= absolute_tol || decrease <= relative_tol * old_error;
}

}  // namespace lcl::backend::internal
