// Behaviour specific to one solver: LM from a poor start, parameters, non-finite residuals,
// the real sphere2500 benchmark against GTSAM's optimum.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include <limits>
#include <stdexcept>
#include <vector>

#include "bad_factors.hpp"
#include "lcl/core/exceptions.hpp"
#include "solver_kinds.hpp"
#include "test_graphs.hpp"

namespace lcl::backend::test {
namespace {

using symbols::X;

TEST(LevenbergMarquardt, ConvergesFromAPoorStart) {
  const TestProblem p = noisyLoop(16, 0.01);
  // Every pose but the anchor kicked by about 0.5 rad and 2 m: metres from the optimum.
  std::mt19937 rng(11);
  Values poor;
  for (Key key : p.initial.keys()) {
    const SE3& T = p.initial.at<SE3>(key);
    poor.insert(key, key == X(0) ? T : T.retract(randomTangent(rng, 0.3, 1.2)));
  }
  const OptimizationResult from_odometry = optimizeLevenbergMarquardt(p.graph, p.initial);
  const OptimizationResult from_poor = optimizeLevenbergMarquardt(p.graph, poor);
  EXPECT_EQ(from_poor.summary.termination, Termination::kConverged) << from_poor.summary.message;
  EXPECT_NEAR(from_poor.summary.final_error, from_odometry.summary.final_error,
              1e-4 * from_odometry.summary.final_error);
  for (Key key : p.initial.keys()) {
    EXPECT_LT(
        from_odometry.values.at<SE3>(key).localCoordinates(from_poor.values.at<SE3>(key)).norm(),
        1e-3)
        << key;
  }
}

TEST(LevenbergMarquardt, BothDampingsReachTheSameOptimum) {
  const TestProblem p = grid(4, 4, 2, 0.02);
  LevenbergMarquardtParams diagonal, identity;
  identity.damping = Damping::kIdentity;
  const double e_diagonal =
      optimizeLevenbergMarquardt(p.graph, p.initial, diagonal).summary.final_error;
  const double e_identity =
      optimizeLevenbergMarquardt(p.graph, p.initial, identity).summary.final_error;
  EXPECT_NEAR(e_diagonal, e_identity, 1e-4 * e_identity);
}

TEST(LevenbergMarquardt, BothLambdaRulesReachTheSameOptimum) {
  // Noisy measurements (0.3 rad / 0.3 m) far from the 0.05 noise model: the first steps fail
  // and lambda has to move.
  const TestProblem p = grid(4, 4, 2, 0.3);
  LevenbergMarquardtParams nielsen, fixed;
  fixed.lambda_update = LambdaUpdate::kFixedFactor;
  const OptimizationResult a = optimizeLevenbergMarquardt(p.graph, p.initial, nielsen);
  const OptimizationResult b = optimizeLevenbergMarquardt(p.graph, p.initial, fixed);
  EXPECT_EQ(a.summary.termination, Termination::kConverged) << a.summary.message;
  EXPECT_EQ(b.summary.termination, Termination::kConverged) << b.summary.message;
  EXPECT_NEAR(a.summary.final_error, b.summary.final_error, 1e-4 * b.summary.final_error);
  EXPECT_LT(a.summary.final_error, 0.1 * a.summary.initial_error);
}

TEST(LevenbergMarquardt, StartedAtTheOptimumItReportsConvergence) {
  // Measurements that the start meets exactly: the error is 0 and no step can lower it. That
  // is convergence, not a failure to decrease.
  FactorGraph graph;
  Values at_optimum;
  const SE3 step(SO3::Exp(Vector3(0, 0, 0.5)), Vector3(1, 0, 0));
  graph.emplace<PriorFactor>(X(0), SE3(), NoiseModel::Isotropic(6, 0.1));
  at_optimum.insert(X(0), SE3());
  for (int k = 1; k < 5; ++k) {
    graph.emplace<BetweenFactor>(X(k - 1), X(k), SE3(), NoiseModel::Isotropic(6, 0.1));
    at_optimum.insert(X(k), SE3());
  }
  ASSERT_EQ(graph.error(at_optimum), 0.0);
  const OptimizationResult result = optimizeLevenbergMarquardt(graph, at_optimum);
  EXPECT_EQ(result.summary.termination, Termination::kConverged) << result.summary.message;
  EXPECT_EQ(result.summary.final_error, 0.0);
  // And from the tight optimum of noisy grids, where rounding decides whether a step helps.
  LevenbergMarquardtParams tight;
  tight.relative_error_tol = 1e-12;
  tight.absolute_error_tol = 1e-12;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const TestProblem p = grid(4, 3, 2, 0.02, seed);
    const OptimizationResult optimum = optimizeLevenbergMarquardt(p.graph, p.initial, tight);
    const OptimizationResult again = optimizeLevenbergMarquardt(p.graph, optimum.values, tight);
    EXPECT_EQ(again.summary.termination, Termination::kConverged) << again.summary.message;
    EXPECT_LE(again.summary.final_error, optimum.summary.final_error);
  }
}

TEST(LevenbergMarquardt, AFailedFirstStepFarFromTheOptimumIsNotConvergence) {
  // A chain with a prior: the linear model reaches zero error, so a step that fails by
  // nonlinearity still predicts a large decrease, and must not end the solve as converged.
  const SE3 step(SO3::Exp(Vector3(0, 0, 0.5)), Vector3(1, 0, 0));
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    FactorGraph graph;
    Values start;
    graph.emplace<PriorFactor>(X(0), SE3(), NoiseModel::Isotropic(6, 1e-2));
    SE3 truth;
    for (int k = 0; k < 12; ++k) {
      if (k > 0) graph.emplace<BetweenFactor>(X(k - 1), X(k), step, NoiseModel::Isotropic(6, 0.1));
      start.insert(X(k), truth.retract(randomTangent(rng, 1.2, 3.0)));
      truth = truth * step;
    }
    const OptimizationResult result = optimizeLevenbergMarquardt(graph, start);
    if (result.summary.message.rfind("predicted", 0) == 0) {
      EXPECT_LT(result.summary.final_error, 1e-6) << "seed " << seed << " stopped early";
    }
  }
}

TEST(GaussNewton, ReportsIterationsAndTime) {
  const TestProblem p = noisyLoop(10, 0.02);
  const OptimizationResult result = optimizeGaussNewton(p.graph, p.initial);
  EXPECT_GE(result.summary.iterations, 2);
  EXPECT_LE(result.summary.iterations, 10);
  EXPECT_GE(result.summary.solve_time_s, 0.0);  // a clock reading, not a speed check
  EXPECT_TRUE(std::isfinite(result.summary.solve_time_s));
  EXPECT_EQ(result.values.size(), p.initial.size());
}

/// Every batch solver throws an E whose message contains `words` on `p`.
template <class E>
void expectEveryBatchSolverThrows(const TestProblem& p, const std::string& words) {
  for (SolverKind kind :
       {SolverKind::kGaussNewton, SolverKind::kLevenbergMarquardt, SolverKind::kCeres}) {
    try {
      solve(kind, p.graph, p.initial);
      ADD_FAILURE() << nameOf(kind) << ": no exception";
    } catch (const E& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos)
          << nameOf(kind) << ": " << e.what();
    }
  }
}

TEST(BatchSolvers, NonFiniteResidualThrowsNamingTheFactorKeys) {
  TestProblem p = noisyLoop(6, 0.02);
  p.graph.emplace<testing::NanPrior>(X(4));
  expectEveryBatchSolverThrows<NumericalError>(p, "x4");
}

/// r(x) on a Vector1 variable x, with dr/dx = 1; the subclass gives r.
class ScalarFactor : public Factor {
 public:
  explicit ScalarFactor(Key key) : Factor({key}) {}
  int dim() const override { return 1; }
  double error(const Values& values) const override {
    const double r = residual(values.at<Vector1>(keys()[0])(0));
    return 0.5 * r * r;
  }
  void linearize(const Values& values, LinearizedFactor& out) const override {
    out.residual = VectorX::Constant(1, residual(values.at<Vector1>(keys()[0])(0)));
    out.jacobians.assign(1, MatrixX::Constant(1, 1, 1.0));
  }

 protected:
  virtual double residual(double x) const = 0;
};

/// r(x) = x - 5, defined only for x <= 2 (NaN beyond, as a model with a domain).
class DefinedUpToTwo final : public ScalarFactor {
 public:
  using ScalarFactor::ScalarFactor;

 private:
  double residual(double x) const override {
    return x <= 2.0 ? x - 5.0 : std::numeric_limits<double>::quiet_NaN();
  }
};

// The Gauss-Newton step lands at x = 5, where the factor is NaN: Levenberg-Marquardt rejects it
// like a worse step and damps until its steps stay inside (it threw there before).
TEST(LevenbergMarquardt, ATrialPointWhereAFactorIsNotFiniteIsARejectedStep) {
  FactorGraph graph;
  graph.emplace<DefinedUpToTwo>(X(0));
  Values initial;
  initial.insert(X(0), Vector1(0.0));
  const OptimizationResult result = optimizeLevenbergMarquardt(graph, initial);
  const double x = result.values.at<Vector1>(X(0))(0);
  EXPECT_LE(x, 2.0);
  EXPECT_GT(x, 1.9) << result.summary.message;
  EXPECT_LT(result.summary.final_error, result.summary.initial_error);
  EXPECT_TRUE(std::isfinite(result.summary.final_error));
  // Gauss-Newton cannot shorten its step: it stops there, keeping the values before it.
  const OptimizationResult gauss_newton = optimizeGaussNewton(graph, initial);
  EXPECT_EQ(gauss_newton.summary.termination, Termination::kNoDecrease);
  EXPECT_NE(gauss_newton.summary.message.find("not finite"), std::string::npos);
  EXPECT_EQ(gauss_newton.values.at<Vector1>(X(0))(0), 0.0);
}

TEST(BatchSolvers, AJacobianOfTheWrongShapeThrowsNamingTheFactorKeys) {
  TestProblem p = noisyLoop(6, 0.02);
  p.graph.add(std::make_shared<testing::WrongShapePrior>(X(3)));
  expectEveryBatchSolverThrows<InvalidArgument>(p, "x3) is 6x7, expected 6x6");
}

// A prior 1e6 m from the initial values makes the SE3 logarithm's Jacobian so ill-conditioned
// that the factorization fails although the graph is constrained: the message says so too.
TEST(BatchSolvers, APriorFarFromTheInitialValuesIsNamedAsAPossibleCause) {
  TestProblem p;
  const NoiseModel odometry = NoiseModel::Isotropic(6, 0.1);
  for (int k = 0; k < 20; ++k) {
    p.initial.insert(X(k), SE3());
    if (k > 0)
      p.graph.emplace<BetweenFactor>(X(k - 1), X(k), SE3(SO3(), Vector3(1, 0, 0)), odometry);
  }
  p.graph.emplace<PriorFactor>(X(0), SE3(SO3(), Vector3(3e5, 1e6, 50)),
                               NoiseModel::Isotropic(6, 1.0));
  expectEveryBatchSolverThrows<IndeterminantSystem>(p, "start closer");
}

TEST(BatchSolvers, AnIterationBudgetIsReportedAsTheIterationsMade) {
  const TestProblem p = noisyLoop(6, 0.2);
  for (int budget : {1, 2, 3}) {
    LevenbergMarquardtParams lm;
    lm.max_iterations = budget;
    EXPECT_EQ(optimizeLevenbergMarquardt(p.graph, p.initial, lm).summary.iterations, budget);
    CeresParams ceres;
    ceres.max_iterations = budget;
    EXPECT_EQ(optimizeCeres(p.graph, p.initial, ceres).summary.iterations, budget);
  }
}

// The message names the parameter, as the headers promise.
template <class Params>
void expectRejectedNaming(const Params& params, const std::string& name) {
  try {
    params.validate();
    ADD_FAILURE() << "no exception for " << name;
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(BatchSolvers, ParamsValidate) {
  GaussNewtonParams gn;
  gn.max_iterations = 0;
  expectRejectedNaming(gn, "max_iterations");
  LevenbergMarquardtParams lm;
  lm.lambda_factor = 1.0;
  expectRejectedNaming(lm, "lambda_factor");
  lm = {};
  lm.lambda_initial = 1e20;
  expectRejectedNaming(lm, "lambda_initial");
  CeresParams ceres;
  ceres.num_threads = 0;
  expectRejectedNaming(ceres, "num_threads");
  EXPECT_NO_THROW(GaussNewtonParams{}.validate());
  EXPECT_NO_THROW(LevenbergMarquardtParams{}.validate());
  EXPECT_NO_THROW(CeresParams{}.validate());
}

TEST(BatchSolvers, TerminationNames) {
  EXPECT_STREQ(toString(Termination::kConverged), "converged");
  EXPECT_STREQ(toString(Termination::kMaxIterations), "max_iterations");
  EXPECT_STREQ(toString(Termination::kNoDecrease), "no_decrease");
  EXPECT_STREQ(toString(Termination::kFailed), "failed");
}

TEST(FactorGraph, KeysAndErrorAndNullFactor) {
  const TestProblem p = noisyLoop(5, 0.02);
  EXPECT_EQ(p.graph.keys(), p.initial.keys());
  EXPECT_EQ(p.graph.size(), 6u);  // prior + 4 odometry + loop closure
  double sum = 0.0;
  for (const FactorPtr& f : p.graph.factors()) sum += f->error(p.initial);
  EXPECT_DOUBLE_EQ(p.graph.error(p.initial), sum);
  FactorGraph graph;
  EXPECT_THROW(graph.add(nullptr), InvalidArgument);
  EXPECT_TRUE(graph.empty());
  // Many at once, in order; one null among them adds none.
  EXPECT_THROW(graph.addAll({p.graph[0], nullptr}), InvalidArgument);
  EXPECT_TRUE(graph.empty());
  graph.addAll(p.graph.factors());
  EXPECT_EQ(graph.size(), p.graph.size());
  EXPECT_EQ(graph[3], p.graph[3]);
  graph.addAll(graph.factors());  // its own factors: appended once more
  EXPECT_EQ(graph.size(), 2 * p.graph.size());
  EXPECT_EQ(graph[p.graph.size() + 3], p.graph[3]);
  graph.add({std::make_shared<PriorFactor>(X(0), SE3(), NoiseModel::Isotropic(6, 1.0))});
}

TEST(LevenbergMarquardt, Sphere2500ReachesGtsamOptimum) {
  TestProblem p;
  const std::string path = std::string(LCL_BUNDLED_DATA_DIR) + "/posegraph/sphere2500.g2o";
  ASSERT_TRUE(readG2o(path, p)) << path << " is missing";
  const OptimizationResult result = optimizeLevenbergMarquardt(p.graph, p.initial);
  // GTSAM 4 LM from the same odometry guess and anchor reaches 675.7425.
  EXPECT_LE(result.summary.final_error, 675.7425 * (1.0 + 1e-4));
  EXPECT_EQ(result.summary.termination, Termination::kConverged) << result.summary.message;
}

/// Runs the batch solver `kind` with `on_iteration` set and the default tolerances.
OptimizationResult solveWithProgress(SolverKind kind, const TestProblem& p, const Values& initial,
                                     const IterationCallback& on_iteration) {
  switch (kind) {
    case SolverKind::kGaussNewton: {
      GaussNewtonParams params;
      params.on_iteration = on_iteration;
      return optimizeGaussNewton(p.graph, initial, params);
    }
    case SolverKind::kLevenbergMarquardt: {
      LevenbergMarquardtParams params;
      params.on_iteration = on_iteration;
      return optimizeLevenbergMarquardt(p.graph, initial, params);
    }
    case SolverKind::kCeres: {
      CeresParams params;
      params.on_iteration = on_iteration;
      return optimizeCeres(p.graph, initial, params);
    }
    case SolverKind::kIncremental:
      break;
  }
  throw std::logic_error("not a batch solver: " + nameOf(kind));
}

constexpr SolverKind kBatchSolvers[] = {SolverKind::kGaussNewton, SolverKind::kLevenbergMarquardt,
                                        SolverKind::kCeres};

/// r(x) = atan(x - 5) on a Vector1: from x = 0 the Gauss-Newton step overshoots to x = 36 and
/// raises the error, so the damped solvers reject steps before they reach x = 5.
class AtanFactor final : public Factor {
 public:
  explicit AtanFactor(Key key) : Factor({key}) {}
  int dim() const override { return 1; }
  double error(const Values& values) const override {
    const double r = std::atan(values.at<Vector1>(keys()[0])(0) - 5.0);
    return 0.5 * r * r;
  }
  void linearize(const Values& values, LinearizedFactor& out) const override {
    const double u = values.at<Vector1>(keys()[0])(0) - 5.0;
    out.residual = VectorX::Constant(1, std::atan(u));
    out.jacobians.assign(1, MatrixX::Constant(1, 1, 1.0 / (1.0 + u * u)));
  }
};

TEST(BatchSolverProgress, EveryIterationIsReportedInOrderWithTheErrorOfTheValuesKept) {
  TestProblem p;
  p.graph.emplace<AtanFactor>(X(0));
  p.initial.insert(X(0), Vector1(0.0));
  for (SolverKind kind : kBatchSolvers) {
    SCOPED_TRACE(nameOf(kind));
    std::vector<IterationProgress> reports;
    const OptimizationResult result = solveWithProgress(
        kind, p, p.initial, [&](const IterationProgress& r) { reports.push_back(r); });
    ASSERT_EQ(static_cast<int>(reports.size()), result.summary.iterations);
    ASSERT_GE(reports.size(), 1u);
    for (std::size_t i = 0; i < reports.size(); ++i) {
      EXPECT_EQ(reports[i].iteration, static_cast<int>(i) + 1);
      EXPECT_LE(reports[i].error, result.summary.initial_error * (1 + 1e-12));
      const double previous = i == 0 ? result.summary.initial_error : reports[i - 1].error;
      EXPECT_LE(reports[i].error, previous * (1 + 1e-12)) << "iteration " << i + 1;
      EXPECT_GE(reports[i].elapsed_s, i == 0 ? 0.0 : reports[i - 1].elapsed_s);
    }
    EXPECT_NEAR(reports.back().error, result.summary.final_error,
                1e-9 * result.summary.initial_error);
  }
}

TEST(BatchSolverProgress, AnExceptionOfTheCallbackEndsTheSolveAndReachesTheCaller) {
  const TestProblem p = grid(3, 3, 2, 0.05);
  for (SolverKind kind : kBatchSolvers) {
    SCOPED_TRACE(nameOf(kind));
    int calls = 0;
    EXPECT_THROW(solveWithProgress(kind, p, p.initial,
                                   [&](const IterationProgress&) {
                                     ++calls;
                                     throw std::runtime_error("cancelled");
                                   }),
                 std::runtime_error);
    EXPECT_EQ(calls, 1);
  }
}

/// r(x) = x - 1, throwing once x has left its start, 0.
class ThrowsAwayFromTheStart final : public ScalarFactor {
 public:
  using ScalarFactor::ScalarFactor;

 private:
  double residual(double x) const override {
    if (x != 0.0) throw std::domain_error("left the start");
    return x - 1.0;
  }
};

// Ceres evaluates the factors on its own threads: the exception must reach the caller all the
// same (before, with two threads, the process usually died).
TEST(BatchSolvers, AnExceptionOfAFactorReachesTheCaller) {
  TestProblem p;
  for (int k = 0; k < 64; ++k) {
    p.graph.emplace<ThrowsAwayFromTheStart>(X(k));
    p.initial.insert(X(k), Vector1(0.0));
  }
  for (SolverKind kind : kBatchSolvers) {
    EXPECT_THROW(solve(kind, p.graph, p.initial), std::domain_error) << nameOf(kind);
  }
  for (int threads : {1, 2, 4}) {
    CeresParams params;
    params.num_threads = threads;
    EXPECT_THROW(optimizeCeres(p.graph, p.initial, params), std::domain_error) << threads;
  }
}

/// Huber that throws from its `throw_from`-th evaluation on (a user kernel calling a library).
class KernelThatThrowsLater final : public RobustKernel {
 public:
  explicit KernelThatThrowsLater(int throw_from) : throw_from_(throw_from) {}
  double loss(double d) const override {
    count();
    return huber_.loss(d);
  }
  double weight(double d) const override {
    count();
    return huber_.weight(d);
  }
  std::string name() const override { return "throws later"; }

 private:
  void count() const {
    if (calls_.fetch_add(1) >= throw_from_) throw std::domain_error("kernel");
  }
  HuberKernel huber_;
  int throw_from_;
  mutable std::atomic<int> calls_{0};
};

TEST(BatchSolvers, AnExceptionOfARobustKernelInsideCeresReachesTheCaller) {
  for (int threads : {1, 2, 4}) {
    TestProblem p = noisyLoop(200, 0.2);
    const auto kernel = std::make_shared<KernelThatThrowsLater>(2000);
    for (int k = 1; k < 200; k += 2) {
      p.graph.emplace<PriorFactor>(X(k), p.initial.at<SE3>(X(k)),
                                   NoiseModel::Isotropic(6, 0.5).withKernel(kernel));
    }
    CeresParams params;
    params.num_threads = threads;
    EXPECT_THROW(optimizeCeres(p.graph, p.initial, params), std::domain_error) << threads;
  }
}

TEST(ReplayProgress, EveryVertexIsReportedOnceInOrder) {
  const TestProblem p = noisyLoop(12, 0.01);
  std::vector<std::size_t> done;
  std::size_t total = 0;
  replayIncrementally(p.graph.factors(), p.initial, {}, {}, 0,
                      [&](std::size_t vertices_done, std::size_t vertices) {
                        done.push_back(vertices_done);
                        total = vertices;
                      });
  ASSERT_EQ(total, p.initial.size());
  ASSERT_EQ(done.size(), total);
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i], i + 1);
}

TEST(ReplayProgress, AnExceptionOfTheCallbackEndsTheReplayAndReachesTheCaller) {
  const TestProblem p = noisyLoop(12, 0.01);
  std::size_t calls = 0;
  EXPECT_THROW(replayIncrementally(p.graph.factors(), p.initial, {}, {}, 0,
                                   [&](std::size_t vertices_done, std::size_t) {
                                     ++calls;
                                     if (vertices_done == 3) throw std::runtime_error("cancelled");
                                   }),
               std::runtime_error);
  EXPECT_EQ(calls, 3u);
}

}  // namespace
}  // namespace lcl::backend::test
