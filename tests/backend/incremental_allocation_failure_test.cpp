// An allocation that fails inside an update (std::bad_alloc from any `new` of the update) leaves
// the smoother as it was: the undo log counts a record only once it is complete. A twin that
// never saw the failure stays bit-identical through later relinearizing updates, which would
// not hold if a node or a column had been restored from a half-written record.
//
// Its own executable: it replaces the global operator new with one that fails on demand.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "incremental_test_graphs.hpp"
#include "lcl/backend/incremental_smoother.hpp"

// GCC sees std::free on what its own operator new returned; both are replaced here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
long g_allocations_until_failure = -1;  // < 0: never fails
}  // namespace

void* operator new(std::size_t size) {
  if (g_allocations_until_failure >= 0 && g_allocations_until_failure-- == 0) {
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace lcl::backend {
namespace {

TEST(IncrementalSmoother, AnAllocationFailingAnywhereInAnUpdateLeavesItAsItWas) {
  const auto g = testing::makeLoopGraph(40, 3);
  for (const auto insertion : {IncrementalSmootherParams::FactorInsertion::kRecompute,
                               IncrementalSmootherParams::FactorInsertion::kRankUpdate}) {
    IncrementalSmootherParams params;
    params.relinearize_skip = 1;
    params.relinearize_threshold = 1e-9;  // every variable moves: every record is written
    params.factor_insertion = insertion;
    int failures = 0;
    for (long k = 0;; ++k) {
      IncrementalSmoother failed(params), twin(params);
      failed.update(g.anchorsThenFactors(), g.initial);
      twin.update(g.anchorsThenFactors(), g.initial);
      const Values before = failed.estimate();
      Values next;
      next.insert(Key(40), before.at<SE3>(Key(39)));
      const std::vector<FactorPtr> odometry = {
          std::make_shared<BetweenFactor>(Key(39), Key(40), SE3(), NoiseModel::Isotropic(6, 0.1))};
      g_allocations_until_failure = k;
      bool threw = false;
      try {
        failed.update(odometry, next);  // the first journaled update: its buffers are empty
      } catch (const std::bad_alloc&) {
        threw = true;
      }
      g_allocations_until_failure = -1;
      if (!threw) break;
      ++failures;
      for (Key key : before.keys()) {
        ASSERT_TRUE(failed.estimate<SE3>(key).isApprox(before.at<SE3>(key), 0.0)) << k;
      }
      ASSERT_EQ(failed.numVariables(), twin.numVariables()) << "allocation " << k;
      for (IncrementalSmoother* smoother : {&failed, &twin}) {
        ASSERT_NO_THROW(smoother->update(odometry, next)) << "allocation " << k;
        for (int step = 0; step < 4; ++step) smoother->update({}, Values());
      }
      ASSERT_EQ(failed.error(), twin.error()) << "allocation " << k;
      for (Key key : twin.estimate().keys()) {
        ASSERT_TRUE(failed.estimate<SE3>(key).isApprox(twin.estimate<SE3>(key), 0.0))
            << "allocation " << k << ", " << key;
      }
    }
    EXPECT_GT(failures, 20);  // the update allocates, so there were places to fail
  }
}

}  // namespace
}  // namespace lcl::backend
