#include "lcl/backend/summary.hpp"

namespace lcl::backend {

const char* toString(Termination termination) {
  switch (termination) {
    case Termination::kConverged:
      return "converged";
    case Termination::kMaxIterations:
      return "max_iterations";
    case Termination::kNoDecrease:
      return "no_decrease";
    case Termination::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace lcl::backend
