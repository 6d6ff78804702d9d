// Regression tests for the working-set capacity of control/qp/solver: one Solver sized for
// maximum dimensions, fed smaller problems whose inequality rows are nearly parallel. Their Gram
// matrix is so ill-conditioned that a row dependent on n active rows can show a pivot far above
// zero_tolerance; before the fix such a row was appended as an (n+1)-th working-set row and the
// next addition popped an empty slot list, writing outside the workspace (seen in closed loop as
// `free(): invalid next size` in ~Solver once the whole-body QP went infeasible). Under
// AddressSanitizer the old code fails here on the first few problems; without it, the working
// set reported by active_count() exceeded n.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/qp/solver.hpp"

namespace corniche::qp {
namespace {

constexpr double kInf = INFINITY;

// Rows a_i = base + scale·noise_i (nearly parallel), x0 in the interior of the box [x0 ± (1+|N|)]
// and equalities A_eq x = A_eq x0 (Gaussian A_eq: full row rank). Feasible variant: upper sides
// a_i x ≤ a_i x0 + |N| only, so x0 is feasible. Infeasible variant: every odd row is the lower
// side a_i x ≥ c + 1 of a neighbour's a_{i-1} x ≤ c; on the box |(a_i - a_{i-1}) x| stays below
// 1 for scale ≤ 1e-3, so no point satisfies both.
Problem nearly_parallel_qp(const Dimensions& d, double scale, bool infeasible, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Problem p(d);
  p.H.setIdentity();
  p.g = Eigen::VectorXd::NullaryExpr(d.n, [&] { return 3.0 * N(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(d.n, [&] { return 0.3 * N(rng); });
  for (int i = 0; i < d.n; ++i) {
    p.lb[i] = x0[i] - 1.0 - 0.5 * std::abs(N(rng));
    p.ub[i] = x0[i] + 1.0 + 0.5 * std::abs(N(rng));
  }
  const Eigen::RowVectorXd base = Eigen::RowVectorXd::NullaryExpr(d.n, [&] { return N(rng); });
  for (int i = 0; i < d.n_ineq; ++i) {
    p.A.row(i) = base + scale * Eigen::RowVectorXd::NullaryExpr(d.n, [&] { return N(rng); });
    const double c = p.A.row(i).dot(x0) + std::abs(N(rng));
    if (infeasible && i % 2 == 1) {
      p.l[i] = p.u[i - 1] + 1.0;
      p.u[i] = kInf;
    } else {
      p.l[i] = -kInf;
      p.u[i] = c;
    }
  }
  p.A_eq = Eigen::MatrixXd::NullaryExpr(d.n_eq, d.n, [&] { return N(rng); });
  p.b_eq = p.A_eq * x0;
  return p;
}

// What must hold after any solve, whatever its status.
void expect_consistent(const Solver& s, const Problem& p, const Result& r) {
  const Dimensions d = p.dimensions();
  ASSERT_EQ(s.x().size(), d.n);
  EXPECT_TRUE(s.x().allFinite()) << r.message;
  // n_eq independent equalities plus the active rows cannot exceed n (rank of the working set)
  EXPECT_LE(s.active_count(), d.n - d.n_eq) << to_string(r.status) << ": " << r.message;
  for (int i = 0; i < d.n_ineq; ++i)
    if (s.ineq_state(i) == RowState::Upper) {
      EXPECT_TRUE(std::isfinite(p.u[i]));
    } else if (s.ineq_state(i) == RowState::Lower) {
      EXPECT_TRUE(std::isfinite(p.l[i]));
    }
}

// The feasible variant's optimum must be feasible (x0 is a witness, checked independently).
void expect_feasible_solution(const Problem& p, const Solver& s) {
  const Eigen::VectorXd x = s.x();
  const double tol = 1e-6;
  EXPECT_LE((p.A_eq * x - p.b_eq).lpNorm<Eigen::Infinity>(), tol);
  const Eigen::VectorXd ax = p.A * x;
  for (int i = 0; i < ax.size(); ++i) EXPECT_LE(ax[i], p.u[i] + tol * (1.0 + std::abs(p.u[i])));
  EXPECT_TRUE(((x - p.lb).array() >= -tol).all());
  EXPECT_TRUE(((p.ub - x).array() >= -tol).all());
}

TEST(Solver, InfeasibleThenFeasibleSmallerProblemsKeepTheWorkingSetWithinN) {
  std::mt19937 rng(1);
  Solver s({12, 4, 12});  // warm start on (default)
  const Dimensions dims[] = {{5, 2, 10}, {3, 0, 6}, {6, 1, 12}, {2, 0, 4}, {4, 2, 8}};
  for (int round = 0; round < 40; ++round) {
    const Dimensions& d = dims[round % 5];
    const double scale = std::pow(10.0, -3 - round % 7);
    const Problem bad = nearly_parallel_qp(d, scale, true, rng);
    const Result rb = s.solve(bad);
    ASSERT_EQ(rb.status, Status::PrimalInfeasible) << "round " << round << ": " << rb.message;
    expect_consistent(s, bad, rb);
    // same sizes next (the warm start keeps the infeasible solve's working set), then others
    const Problem good = nearly_parallel_qp(d, scale, false, rng);
    const Result rg = s.solve(good);
    ASSERT_EQ(rg.status, Status::Optimal) << "round " << round << ": " << rg.message;
    expect_consistent(s, good, rg);
    expect_feasible_solution(good, s);
  }
}

TEST(Solver, RandomNearlyDegenerateProblemsThroughOneSolver) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> n_of(1, 8), neq_of(0, 3), ni_of(1, 14), exp_of(3, 9);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Solver s({10, 4, 14});
  int infeasible = 0, optimal = 0;
  for (int k = 0; k < 400; ++k) {
    Dimensions d{n_of(rng), neq_of(rng), ni_of(rng)};
    d.n_eq = std::min(d.n_eq, d.n - 1);
    const bool bad = U(rng) < 0.5;
    const double scale = std::pow(10.0, -exp_of(rng));
    const Problem p = nearly_parallel_qp(d, scale, bad && d.n_ineq >= 2, rng);
    s.settings().warm_start = U(rng) < 0.8;
    const Result r = s.solve(p);
    expect_consistent(s, p, r);
    if (bad && d.n_ineq >= 2) {
      EXPECT_EQ(r.status, Status::PrimalInfeasible) << "problem " << k << ": " << r.message;
      infeasible += r.status == Status::PrimalInfeasible;
    } else {
      EXPECT_EQ(r.status, Status::Optimal) << "problem " << k << ": " << r.message;
      if (r.status == Status::Optimal) expect_feasible_solution(p, s);
      optimal += r.status == Status::Optimal;
    }
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(infeasible, 100);
  EXPECT_GT(optimal, 100);
}

}  // namespace
}  // namespace corniche::qp
