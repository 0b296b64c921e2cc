// validate() of the solver parameter structs.

#include <cmath>
#include <string>

#include "lcl/backend/ceres_solver.hpp"
#include "lcl/backend/gauss_newton.hpp"
#include "lcl/backend/levenberg_marquardt.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::backend {
namespace {

void require(bool ok, const char* params, const char* name, double value, const char* rule) {
  if (!ok) {
    throw InvalidArgument(std::string(params) + "." + name + " = " + numberForMessage(value) +
                          ": must be " + rule);
  }
}

void requireTolerance(const char* params, const char* name, double value) {
  require(std::isfinite(value) && value >= 0.0, params, name, value, "finite and >= 0");
}

}  // namespace

void GaussNewtonParams::validate() const {
  constexpr const char* kName = "GaussNewtonParams";
  require(max_iterations > 0, kName, "max_iterations", max_iterations, "> 0");
  requireTolerance(kName, "relative_error_tol", relative_error_tol);
  requireTolerance(kName, "absolute_error_tol", absolute_error_tol);
}

void LevenbergMarquardtParams::validate() const {
  constexpr const char* kName = "LevenbergMarquardtParams";
  require(max_iterations > 0, kName, "max_iterations", max_iterations, "> 0");
  requireTolerance(kName, "relative_error_tol", relative_error_tol);
  requireTolerance(kName, "absolute_error_tol", absolute_error_tol);
  require(std::isfinite(lambda_min) && lambda_min > 0.0, kName, "lambda_min", lambda_min,
          "finite and > 0");
  require(std::isfinite(lambda_max) && lambda_max >= lambda_min, kName, "lambda_max", lambda_max,
          "finite and >= lambda_min");
  require(lambda_initial >= lambda_min && lambda_initial <= lambda_max, kName, "lambda_initial",
          lambda_initial, "in [lambda_min, lambda_max]");
  require(std::isfinite(lambda_factor) && lambda_factor > 1.0, kName, "lambda_factor",
          lambda_factor, "finite and > 1");
}

void CeresParams::validate() const {
  constexpr const char* kName = "CeresParams";
  require(max_iterations > 0, kName, "max_iterations", max_iterations, "> 0");
  requireTolerance(kName, "function_tolerance", function_tolerance);
  requireTolerance(kName, "gradient_tolerance", gradient_tolerance);
  requireTolerance(kName, "parameter_tolerance", parameter_tolerance);
  require(num_threads > 0, kName, "num_threads", num_threads, "> 0");
}

}  // namespace lcl::backend
