// Solver::solve must not allocate: malloc is interposed in this test binary and counted while
// solve runs (cold, warm, failing and smaller-than-maximum problems).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/qp/condensed_factor.hpp"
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
    // the bordered factor (Problem::dense_tail): a leading block of 2n/3 and its border
    k.problem.dense_tail = d.n / 3;
    k.problem.H(0, 0) *= 1.0 + 1e-12;  // a new H: refactorised
    EXPECT_EQ(count_solve(s, k.problem, UpdateAll, &st), 0) << "bordered n=" << d.n;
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

TEST(NoAllocation, CondensedFactorAndSolveFactoredNeverAllocate) {
  ASSERT_TRUE(test::allocation_counting_works());
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  const int K = 20, nx = 6, nu = 24, n = K * nu;
  CondensedFactor cf(K, nx, nu);
  for (int k = 0; k < K; ++k) {
    cf.A[k] = Eigen::MatrixXd::Identity(nx, nx) +
              0.1 * Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return N(rng); });
    cf.B[k] = Eigen::MatrixXd::NullaryExpr(nx, nu, [&] { return N(rng); });
    cf.W[k] = Eigen::MatrixXd::Identity(nx, nx);
    cf.R[k] = 1e-3 * Eigen::MatrixXd::Identity(nu, nu);
  }
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  int bad = 0;
  EXPECT_EQ(test::allocations_during([&] { bad = cf.compute(F); }), 0);
  ASSERT_EQ(bad, -1);
  Problem p({n, K, 2 * n});
  for (int i = 0; i < n; ++i) {
    p.g[i] = N(rng);
    p.A(2 * i, i) = 1.0, p.u[2 * i] = 0.1;
    p.A(2 * i + 1, i) = 1.0, p.A(2 * i + 1, (i + 7) % n) = 0.5, p.l[2 * i + 1] = -0.1;
  }
  for (int k = 0; k < K; ++k) p.A_eq.block(k, k * nu, 1, nu).setOnes();
  Solver s(p.dimensions());
  Status st;
  auto solve = [&](unsigned changed) {
    return test::allocations_during(
        [&] { st = s.solve_factored(p, F, Triangle::Upper, changed).status; });
  };
  EXPECT_EQ(solve(UpdateAll), 0) << "cold";
  EXPECT_EQ(st, Status::Optimal);
  p.g *= 1.1;
  EXPECT_EQ(solve(UpdateVectors), 0) << "warm";
  EXPECT_EQ(st, Status::Optimal);
  EXPECT_EQ(solve(UpdateHessian | UpdateVectors), 0) << "warm, new factor";
  EXPECT_EQ(st, Status::Optimal);
  EXPECT_EQ(
      test::allocations_during([&] {
        bad = cf.compute(s.factor_storage(n));
        st = s.solve_factored_in_place(p, Triangle::Upper, UpdateHessian | UpdateVectors).status;
      }),
      0)
      << "in place";
  EXPECT_EQ(st, Status::Optimal);
}

}  // namespace
}  // namespace corniche::qp
