// Cross-check of Solver against IPOPT (an independent interior-point method) on random QPs
// that are not built around a known optimum.
#include <gtest/gtest.h>

#include <random>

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

}  // namespace
}  // namespace corniche::qp
