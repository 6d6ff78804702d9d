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

}  // namespace
}  // namespace corniche::qp
