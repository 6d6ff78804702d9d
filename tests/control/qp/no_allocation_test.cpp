// Solver::solve must not allocate: malloc is interposed in this test binary and counted while
// solve runs (cold, warm, failing and smaller-than-maximum problems).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/qp/solver.hpp"
#include "tests/control/qp/random_qp.hpp"
#include "tests/support/allocation_counter.hpp"

namespace corniche::qp {
namespace {

long count_solve(Solver& s, const Problem& p, unsigned changed, Status* status) {
  return test::allocations_during([&] { *status = s.solve(p, changed).status; });
}

TEST(NoAllocation, SolveNeverAllocates) {
  // the counter itself must see allocations, or the test proves nothing
  ASSERT_TRUE(test::allocation_counting_works());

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
