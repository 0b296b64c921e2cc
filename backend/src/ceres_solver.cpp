// Ceres adapter. Storage of a variable in Ceres ("ambient" layout):
//   SE3: [qx qy qz qw tx ty tz] (Eigen's quaternion coefficient order, then translation);
//   SO3: [qx qy qz qw];  VectorN: its N entries.
// The manifold's Plus is lcl's retract, `T * Exp(delta)`. Its PlusJacobian is [I; 0]
// (ambient x tangent) while every cost function reports [J_tangent | 0]: the product Ceres
// forms, J_ambient * PlusJacobian, is then exactly lcl's tangent Jacobian, and Ceres never uses
// the ambient Jacobian on its own. Robust kernels become a ceres::LossFunction on the squared
// whitened norm s = d^2 with rho_ceres(s) = 2 rho(d), rho'(s) = w(d), rho''(s) = 0 (the IRLS
// approximation, so Ceres' cost is exactly FactorGraph::error).

#include "lcl/backend/ceres_solver.hpp"

#include <ceres/ceres.h>

#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "normal_equations.hpp"
#include "serial_openmp.hpp"
#include "solver_support.hpp"
#include "sparse_cholesky.hpp"

namespace lcl::backend {
namespace {

int ambientSize(const Value& value) {
  if (std::holds_alternative<SE3>(value)) return 7;
  if (std::holds_alternative<SO3>(value)) return 4;
  return tangentDim(value);
}

void toAmbient(const Value& value, double* out) {
  std::visit(
      [out](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, SE3>) {
          Eigen::Map<Eigen::Vector4d> q(out);
          Eigen::Map<Vector3> t(out + 4);
          q = v.quaternion().coeffs();
          t = v.translation();
        } else if constexpr (std::is_same_v<T, SO3>) {
          Eigen::Map<Eigen::Vector4d> q(out);
          q = v.quaternion().coeffs();
        } else {
          Eigen::Map<T> x(out);
          x = v;
        }
      },
      value);
}

/// The value of the same type as `like` stored at `x`.
Value fromAmbient(const Value& like, const double* x) {
  return std::visit(
      [x](const auto& v) -> Value {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, SE3>) {
          return SE3(Eigen::Quaterniond(x[3], x[0], x[1], x[2]), Vector3(x[4], x[5], x[6]));
        } else if constexpr (std::is_same_v<T, SO3>) {
          return SO3(Eigen::Quaterniond(x[3], x[0], x[1], x[2]));
        } else {
          return T(Eigen::Map<const T>(x));
        }
      },
      like);
}

/// `x ⊕ delta` with lcl's retract for the type of `prototype` (see the file comment).
class ValueManifold final : public ceres::Manifold {
 public:
  explicit ValueManifold(Value prototype)
      : prototype_(std::move(prototype)),
        ambient_(ambientSize(prototype_)),
        tangent_(tangentDim(prototype_)) {}
  int AmbientSize() const override { return ambient_; }
  int TangentSize() const override { return tangent_; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Value moved =
        retract(fromAmbient(prototype_, x), Eigen::Map<const VectorX>(delta, tangent_));
    toAmbient(moved, x_plus_delta);
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    selector(jacobian, ambient_, tangent_);
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const VectorX d = localCoordinates(fromAmbient(prototype_, x), fromAmbient(prototype_, y));
    Eigen::Map<VectorX>(y_minus_x, tangent_) = d;
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    selector(jacobian, tangent_, ambient_);
    return true;
  }

 private:
  /// Row-major rows x cols matrix with ones on the leading diagonal.
  static void selector(double* out, int rows, int cols) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out, rows,
                                                                                       cols)
        .setIdentity();
  }

  Value prototype_;
  int ambient_;
  int tangent_;
};

/// The first exception a factor or its kernel threw during the solve. It must not unwind through
/// Ceres (with num_threads > 1 that ends the process): Evaluate() reports a failed evaluation
/// instead, the solve is aborted after the iteration, and the caller gets the exception.
class FactorFailure final : public ceres::IterationCallback {
 public:
  void record() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) first_ = std::current_exception();
    failed_ = true;
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return failed_ ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr first_;
  std::atomic<bool> failed_{false};
};

/// Ceres loss for an lcl kernel on the squared whitened norm. A kernel that throws counts as
/// Gaussian for that evaluation and its exception goes to `failure`.
class KernelLoss final : public ceres::LossFunction {
 public:
  KernelLoss(RobustKernelPtr kernel, FactorFailure& failure)
      : kernel_(std::move(kernel)), failure_(failure) {}
  void Evaluate(double s, double rho[3]) const override {
    try {
      const double d = std::sqrt(s);
      rho[0] = 2.0 * kernel_->loss(d);
      rho[1] = kernel_->weight(d);
    } catch (...) {
      failure_.record();
      rho[0] = s;
      rho[1] = 1.0;
    }
    rho[2] = 0.0;
  }

 private:
  RobustKernelPtr kernel_;
  FactorFailure& failure_;
};

/// Residual and Jacobians of one lcl factor. A NoiseModelFactor reports its whitened residual
/// (its kernel goes to a KernelLoss); any other factor its linearize() output.
class FactorCost final : public ceres::CostFunction {
 public:
  FactorCost(FactorPtr factor, const Values& initial, FactorFailure& failure)
      : factor_(std::move(factor)), failure_(failure) {
    noise_factor_ = dynamic_cast<const NoiseModelFactor*>(factor_.get());
    set_num_residuals(factor_->dim());
    for (Key key : factor_->keys()) {
      const Value& value = initial.valueAt(key);
      mutable_parameter_block_sizes()->push_back(ambientSize(value));
      local_.insert(key, value);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    try {
      return evaluate(parameters, residuals, jacobians);
    } catch (...) {
      failure_.record();
      return false;
    }
  }

 private:
  bool evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
    const KeyVector& keys = factor_->keys();
    for (std::size_t k = 0; k < keys.size(); ++k) {
      local_.update(keys[k], fromAmbient(local_.valueAt(keys[k]), parameters[k]));
    }
    if (noise_factor_) {
      const MatrixX& R = noise_factor_->noiseModel().sqrtInformation();
      lin_.residual =
          R * noise_factor_->unwhitenedError(local_, jacobians ? &lin_.jacobians : nullptr);
      for (MatrixX& J : lin_.jacobians) J = R * J;
    } else {
      factor_->linearize(local_, lin_);
    }
    Eigen::Map<VectorX>(residuals, num_residuals()) = lin_.residual;
    if (!lin_.residual.allFinite()) return false;
    if (!jacobians) return true;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (!jacobians[k]) continue;
      const MatrixX& J = lin_.jacobians[k];
      const int ambient = parameter_block_sizes()[k];
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
          jacobians[k], num_residuals(), ambient);
      out.setZero();
      out.leftCols(J.cols()) = J;
    }
    return true;
  }

  FactorPtr factor_;
  FactorFailure& failure_;
  const NoiseModelFactor* noise_factor_ = nullptr;
  mutable Values local_;
  mutable LinearizedFactor lin_;
};

Termination terminationOf(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
      return Termination::kConverged;
    case ceres::NO_CONVERGENCE:
      return Termination::kMaxIterations;
    default:
      return Termination::kFailed;
  }
}

/// Passes Ceres' iterations after its iteration 0 to an IterationCallback, with the cost of the
/// values kept (after a rejected step Ceres reports the candidate's). An exception of the
/// callback aborts the solve and is kept for the caller to rethrow (it does not cross Ceres).
class ProgressRelay final : public ceres::IterationCallback {
 public:
  ProgressRelay(const lcl::backend::IterationCallback& on_iteration,
                const internal::Stopwatch& stopwatch)
      : on_iteration_(on_iteration), stopwatch_(stopwatch) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration == 0 || summary.step_is_successful) kept_cost_ = summary.cost;
    if (summary.iteration == 0) return ceres::SOLVER_CONTINUE;
    try {
      internal::reportIteration(on_iteration_, summary.iteration, kept_cost_, stopwatch_);
    } catch (...) {
      failure_ = std::current_exception();
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }

  void rethrowFailure() const {
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  const lcl::backend::IterationCallback& on_iteration_;
  const internal::Stopwatch& stopwatch_;
  double kept_cost_ = 0.0;
  std::exception_ptr failure_;
};

}  // namespace

OptimizationResult optimizeCeres(const FactorGraph& graph, const Values& initial,
                                 const CeresParams& params) {
  params.validate();
  const internal::Stopwatch stopwatch;
  // The same checks as the lcl solvers (keys, unconstrained variables, missing prior).
  {
    internal::CholmodCommon common;
    internal::NormalEquations system(graph, initial, common);
    if (system.dim() > 0) {
      internal::SparseCholesky cholesky(common);
      cholesky.analyze(system.hessian());
      system.linearize(initial);
      const int failed_column = cholesky.factorize(system.hessian());
      if (failed_column >= 0) internal::throwIndeterminant(system, failed_column);
    }
  }

  const KeyVector keys = initial.keys();
  std::vector<std::vector<double>> storage(keys.size());
  std::unordered_map<Key, double*> block_of_key;
  FactorFailure failure;
  ceres::Problem problem;
  for (std::size_t v = 0; v < keys.size(); ++v) {
    const Value& value = initial.valueAt(keys[v]);
    storage[v].resize(ambientSize(value));
    toAmbient(value, storage[v].data());
    block_of_key[keys[v]] = storage[v].data();
    problem.AddParameterBlock(storage[v].data(), ambientSize(value), new ValueManifold(value));
  }
  for (const FactorPtr& factor : graph.factors()) {
    std::vector<double*> blocks;
    for (Key key : factor->keys()) blocks.push_back(block_of_key.at(key));
    const auto* noise_factor = dynamic_cast<const NoiseModelFactor*>(factor.get());
    ceres::LossFunction* loss = nullptr;
    if (noise_factor && noise_factor->noiseModel().isRobust()) {
      loss = new KernelLoss(noise_factor->noiseModel().kernel(), failure);
    }
    problem.AddResidualBlock(new FactorCost(factor, initial, failure), loss, blocks);
  }

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.max_num_iterations = params.max_iterations;
  options.function_tolerance = params.function_tolerance;
  options.gradient_tolerance = params.gradient_tolerance;
  options.parameter_tolerance = params.parameter_tolerance;
  options.num_threads = params.num_threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ProgressRelay progress(params.on_iteration, stopwatch);
  options.callbacks.push_back(&failure);
  if (params.on_iteration) options.callbacks.push_back(&progress);
  ceres::Solver::Summary ceres_summary;
  {
    const internal::SerialOpenMpScope serial;  // Ceres factorizes with the same CHOLMOD
    ceres::Solve(options, &problem, &ceres_summary);
  }
  failure.rethrow();
  progress.rethrowFailure();

  OptimizationResult result{initial, {}};
  for (std::size_t v = 0; v < keys.size(); ++v) {
    result.values.update(keys[v], fromAmbient(initial.valueAt(keys[v]), storage[v].data()));
  }
  Summary& summary = result.summary;
  // Ceres' iteration 0 evaluates the start and takes no step; it counts among its successful
  // steps, so max_num_iterations = k reports k + 1.
  summary.iterations =
      ceres_summary.iterations.empty() ? 0 : static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary.initial_error = internal::checkedError(graph, initial);
  summary.final_error = internal::checkedError(graph, result.values);
  summary.termination = terminationOf(ceres_summary.termination_type);
  summary.message = ceres_summary.message;
  summary.solve_time_s = stopwatch.seconds();
  return result;
}

}  // namespace lcl::backend
