// Solver::solve must not allocate: malloc is interposed in this test binary and counted while
// solve runs (cold, warm, failing and smaller-than-maximum problems).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <random>

#include "control/qp/solver.hpp"
#include "tests/control/qp/random_qp.hpp"

namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
}  // namespace

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_mallocs;
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t n, size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_mallocs;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_mallocs;
  return __libc_realloc(p, size);
}

namespace corniche::qp {
namespace {

long count_solve(Solver& s, const Problem& p, unsigned changed, Status* status) {
  g_mallocs = 0;
  g_counting = true;
  const Result r = s.solve(p, changed);
  g_counting = false;
  *status = r.status;
  return g_mallocs.load();
}

TEST(NoAllocation, SolveNeverAllocates) {
  // the counter itself must see allocations, or the test proves nothing
  g_mallocs = 0;
  g_counting = true;
  void* volatile probe = std::malloc(64);
  g_counting = false;
  std::free(probe);
  ASSERT_EQ(g_mallocs.load(), 1);

  std::mt19937 rng(4);
  const Dimensions max{480, 80, 720};
  Solver s(max);
  Status st;
  for (const Dimensions& d :
       {Dimensions{480, 80, 720}, Dimensions{100, 36, 100}, Dimensions{16, 0, 32}}) {
    testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.3, rng);
    EXPECT_EQ(count_solve(s, k.problem, UpdateAll, &st), 0) << "cold n=" << d.n;
    EXPECT_EQ(st, Status::Optimal);
    k.problem.g *= 1.01;
    EXPECT_EQ(count_solve(s, k.problem, UpdateVectors, &st), 0) << "warm n=" << d.n;
    EXPECT_EQ(st, Status::Optimal);
  }
  Problem bad({10, 0, 0});
  bad.H.setIdentity();
  bad.g[3] = NAN;
  EXPECT_EQ(count_solve(s, bad, UpdateAll, &st), 0);
  EXPECT_EQ(st, Status::InvalidInput);
  Problem nonconvex({10, 0, 0});
  nonconvex.H = -Eigen::MatrixXd::Identity(10, 10);
  EXPECT_EQ(count_solve(s, nonconvex, UpdateAll, &st), 0);
  EXPECT_EQ(st, Status::NonConvex);
  Problem lp({10, 0, 1});
  lp.g.setOnes();
  lp.A.setOnes();
  lp.l << -1;
  lp.lb.setConstant(-1);
  EXPECT_EQ(count_solve(s, lp, UpdateAll, &st), 0);
  EXPECT_EQ(st, Status::Optimal);
}

}  // namespace
}  // namespace corniche::qp
