// Cross-check of Solver against IPOPT (an independent interior-point method) on random QPs
// that are not built around a known optimum, and on the benchmark's problem families (the
// issue asks the same optimum as IPOPT to 1e-6 relative on them).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "bench/control/qp/problems.hpp"
#include "control/qp/condensed_factor.hpp"
#include "control/qp/reference/ipopt_reference.hpp"
#include "control/qp/solver.hpp"
#include "tests/control/qp/random_qp.hpp"

namespace corniche::qp {
namespace {

TEST(IpoptCrossCheck, RandomProblemsAgree) {
  std::mt19937 rng(2024);
  reference::IpoptQp ipopt(1e-10);
  const Dimensions dims[] = {{5, 0, 5}, {16, 0, 32}, {40, 10, 30}, {80, 30, 80}};
  for (const Dimensions& d : dims) {
    Solver s(d);
    for (int trial = 0; trial < 6; ++trial) {
      const Problem p = testing::random_feasible_qp(d, 1e3, rng);
      const Result r = s.solve(p);
      ASSERT_EQ(r.status, Status::Optimal) << r.message;
      EXPECT_LE(kkt_residuals(p, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds()).max(), 1e-9);
      const reference::IpoptResult ref = ipopt.solve(p);
      ASSERT_TRUE(ref.optimal) << "IPOPT status " << ref.status;
      const double scale = 1.0 + std::abs(ref.objective);
      EXPECT_NEAR(r.objective, ref.objective, 1e-7 * scale) << "n=" << d.n << " trial " << trial;
      EXPECT_LT((s.x() - ref.x).lpNorm<Eigen::Infinity>() / (1.0 + ref.x.lpNorm<Eigen::Infinity>()),
                1e-5)
          << "n=" << d.n << " trial " << trial;
    }
  }
}

// Each family's first cycles, cold (the dense path) and, for the preview, through the Riccati
// factor (solve_factored): objective within 1e-6 relative of IPOPT's, both evaluated with the
// dense H by objective(); Solver's own KKT residuals ≤ 1e-9. x is compared loosely: on the
// preview family (eigenvalues 1e-3 … 1.5e5) IPOPT's x is the less accurate one (README).
TEST(IpoptCrossCheck, BenchmarkFamiliesHaveTheSameOptimum) {
  struct Family {
    std::string name;
    bench::Sequence seq;
  };
  const Family families[] = {{"lipm16", bench::lipm_walking(2)},
                             {"wholebody60", bench::whole_body(36, 8, 2)},
                             {"wholebody100", bench::whole_body(40, 20, 2)},
                             {"preview240", bench::multi_contact_preview(2, 2)},
                             {"preview480", bench::multi_contact_preview(4, 1)}};
  reference::IpoptQp ipopt(1e-10);
  for (const Family& f : families) {
    const Dimensions d = f.seq.problems[0].dimensions();
    Solver dense(d), structured(d);
    dense.settings().warm_start = false;
    for (size_t t = 0; t < f.seq.problems.size(); ++t) {
      const Problem& p = f.seq.problems[t];
      const reference::IpoptResult ref = ipopt.solve(p);
      ASSERT_TRUE(ref.optimal) << f.name << ": IPOPT status " << ref.status;
      const double scale = std::max(1.0, std::abs(ref.objective));
      const Result r = dense.solve(p);
      ASSERT_EQ(r.status, Status::Optimal) << f.name << ": " << r.message;
      EXPECT_LE(kkt_residuals(p, dense.x(), dense.y_eq(), dense.y_ineq(), dense.y_bounds()).max(),
                1e-9)
          << f.name;
      EXPECT_LE(std::abs(objective(p, dense.x()) - ref.objective) / scale, 1e-6) << f.name;
      EXPECT_LE((dense.x() - ref.x).lpNorm<Eigen::Infinity>() /
                    std::max(1.0, ref.x.lpNorm<Eigen::Infinity>()),
                1e-2)
          << f.name;
      if (f.seq.mpc_A.empty()) continue;
      const int K = static_cast<int>(f.seq.mpc_A.size());
      CondensedFactor cf(K, static_cast<int>(f.seq.mpc_A[0].rows()),
                         static_cast<int>(f.seq.mpc_B[0].cols()));
      cf.A = f.seq.mpc_A;
      cf.B = f.seq.mpc_B;
      cf.W = f.seq.mpc_W;
      cf.R = f.seq.mpc_R;
      ASSERT_EQ(cf.compute(structured.factor_storage(d.n)), -1);
      const Result rs = structured.solve_factored_in_place(p, Triangle::Upper);
      ASSERT_EQ(rs.status, Status::Optimal) << f.name << ": " << rs.message;
      EXPECT_LE(std::abs(objective(p, structured.x()) - ref.objective) / scale, 1e-6) << f.name;
    }
  }
}

// An arrowhead H (Problem::dense_tail: the bordered factor) with rows straddling a force block
// coupled to the border and an uncoupled one after it, the uncoupled one holding the row's
// last non-zero: L⁻¹a reaches the border through the coupled block. Problems not built around
// their optimum, against IPOPT.
TEST(IpoptCrossCheck, RowsStraddlingACoupledAndAnUncoupledBlockAgree) {
  std::mt19937 rng(99);
  reference::IpoptQp ipopt(1e-10);
  const Dimensions d{30, 4, 16};
  const int nacc = 12, nf = d.n - nacc, points = nf / 3;
  std::normal_distribution<double> N;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::uniform_int_distribution<int> coupled(0, points / 2 - 1), free(points / 2, points - 1);
  Solver s(d);
  int straddling_active = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Problem p(d);
    p.H = testing::random_arrowhead_spd(d.n, nacc, nf / 2, rng);
    p.dense_tail = nacc;
    p.g = Eigen::VectorXd::NullaryExpr(d.n, [&] { return 5 * N(rng); });
    const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(d.n, [&] { return N(rng); });
    p.A.setZero();
    p.A_eq.setZero();
    for (int i = 0; i < d.n_ineq; ++i) {
      const int a = 3 * coupled(rng), b = 3 * free(rng);
      for (int k = 0; k < 3; ++k) p.A(i, a + k) = N(rng), p.A(i, b + k) = N(rng);
    }
    p.A_eq.row(0).tail(nacc) = Eigen::RowVectorXd::NullaryExpr(nacc, [&] { return N(rng); });
    for (int k = 0; k < 3; ++k) p.A_eq(1, k) = N(rng), p.A_eq(1, nf - 3 + k) = N(rng);
    p.A_eq.bottomRows(2) = Eigen::MatrixXd::NullaryExpr(2, d.n, [&] { return N(rng); });
    p.b_eq = p.A_eq * x0;
    const Eigen::VectorXd ax = p.A * x0;
    for (int i = 0; i < d.n_ineq; ++i) {  // tight: most rows end up active
      p.l[i] = ax[i] - 0.05 * U(rng);
      p.u[i] = ax[i] + 0.05 * U(rng);
    }
    for (int i = 0; i < d.n; ++i) {
      if (U(rng) < 0.5) p.lb[i] = x0[i] - U(rng);
      if (U(rng) < 0.5) p.ub[i] = x0[i] + U(rng);
    }
    const Result r = s.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << "trial " << trial << ": " << r.message;
    EXPECT_LE(kkt_residuals(p, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds()).max(), 1e-9);
    const reference::IpoptResult ref = ipopt.solve(p);
    ASSERT_TRUE(ref.optimal) << "IPOPT status " << ref.status;
    EXPECT_NEAR(r.objective, ref.objective, 1e-7 * (1.0 + std::abs(ref.objective)))
        << "trial " << trial;
    EXPECT_LT((s.x() - ref.x).lpNorm<Eigen::Infinity>() / (1.0 + ref.x.lpNorm<Eigen::Infinity>()),
              1e-5)
        << "trial " << trial;
    for (int i = 0; i < d.n_ineq; ++i) straddling_active += s.ineq_state(i) != RowState::Inactive;
  }
  EXPECT_GT(straddling_active, 12);
}

}  // namespace
}  // namespace corniche::qp
