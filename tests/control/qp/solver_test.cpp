// Tests of control/qp/solver: analytic optima, random problems with optima known by
// construction, certificates via kkt_residuals, failure statuses, degeneracy and warm start.
#include "control/qp/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "tests/control/qp/random_qp.hpp"

namespace corniche::qp {
namespace {

constexpr double kInf = INFINITY;

KktResiduals residuals(const Problem& p, const Solver& s) {
  return kkt_residuals(p, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds());
}

TEST(Solver, UnconstrainedIsMinusHInverseG) {
  Problem p({3, 0, 0});
  p.H << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  p.g << 1, -2, 3;
  Solver s({3, 0, 0});
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  const Eigen::VectorXd expected = -p.H.ldlt().solve(p.g);
  EXPECT_LT((s.x() - expected).norm(), 1e-12);
  EXPECT_NEAR(r.objective, 0.5 * expected.dot(p.H * expected) + p.g.dot(expected), 1e-12);
}

TEST(Solver, ProjectionOnABoxIsAClamp) {
  // min ½‖x - c‖²  s.t.  -1 ≤ x ≤ 1: x = clamp(c), y_b = c - x
  Problem p({4, 0, 0});
  p.H.setIdentity();
  const Eigen::Vector4d c(2.0, -3.0, 0.5, -0.25);
  p.g = -c;
  p.lb.setConstant(-1.0);
  p.ub.setConstant(1.0);
  Solver s({4, 0, 0});
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  const Eigen::Vector4d x(1.0, -1.0, 0.5, -0.25);
  EXPECT_LT((s.x() - x).norm(), 1e-12);
  EXPECT_LT((s.y_bounds() - (c - x)).norm(), 1e-12);
  EXPECT_EQ(s.bound_state(0), RowState::Upper);
  EXPECT_EQ(s.bound_state(1), RowState::Lower);
  EXPECT_EQ(s.bound_state(2), RowState::Inactive);
}

TEST(Solver, MinimumNormPointOfAHyperplane) {
  // min ½‖x‖² s.t. Σx = 1: x = 1/n, y = -1/n
  const int n = 5;
  Problem p({n, 1, 0});
  p.H.setIdentity();
  p.A_eq.setOnes();
  p.b_eq << 1.0;
  Solver s({n, 1, 0});
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_LT((s.x().array() - 1.0 / n).abs().maxCoeff(), 1e-14);
  EXPECT_NEAR(s.y_eq()[0], -1.0 / n, 1e-14);
}

TEST(Solver, TwoSidedInequalityActiveOnEitherSide) {
  // min ½(x0² + x1²) - 3x0 - 3x1 s.t. 0 ≤ x0 + x1 ≤ 2 → x = (1, 1), y = 2 (upper side)
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.g << -3, -3;
  p.A << 1, 1;
  p.l << 0;
  p.u << 2;
  Solver s({2, 0, 1});
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_LT((s.x() - Eigen::Vector2d(1, 1)).norm(), 1e-13);
  EXPECT_NEAR(s.y_ineq()[0], 2.0, 1e-13);
  EXPECT_EQ(s.ineq_state(0), RowState::Upper);
  p.g << 3, 3;  // now the lower side: x = (0, 0), y = -3
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_LT(s.x().norm(), 1e-13);
  EXPECT_NEAR(s.y_ineq()[0], -3.0, 1e-13);
  EXPECT_EQ(s.ineq_state(0), RowState::Lower);
}

TEST(Solver, RandomProblemsMatchTheirConstructedOptimum) {
  std::mt19937 rng(7);
  const Dimensions dims[] = {{8, 0, 12}, {16, 0, 32}, {30, 5, 40}, {60, 20, 60}, {100, 36, 100}};
  for (const Dimensions& d : dims) {
    Solver s(d);
    for (int trial = 0; trial < 10; ++trial) {
      const testing::KnownQp k = testing::random_known_qp(d, 1e3, 0.4, rng);
      const Result r = s.solve(k.problem);
      ASSERT_EQ(r.status, Status::Optimal)
          << "n=" << d.n << " trial " << trial << ": " << r.message;
      const double scale = 1.0 + k.x.lpNorm<Eigen::Infinity>();
      EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>() / scale, 1e-8) << "n=" << d.n;
      EXPECT_LT((s.y_ineq() - k.y_ineq).lpNorm<Eigen::Infinity>(), 1e-7);
      const KktResiduals kkt = residuals(k.problem, s);
      EXPECT_LE(kkt.max(), 1e-9) << "n=" << d.n << " stat " << kkt.stationarity << " primal "
                                 << kkt.primal_feasibility << " dual " << kkt.dual_feasibility
                                 << " compl " << kkt.complementarity;
      EXPECT_NEAR(r.objective, objective(k.problem, k.x), 1e-8 * (1 + std::abs(r.objective)));
    }
  }
}

TEST(Solver, RandomFeasibleProblemsHaveSmallKktResiduals) {
  // Problems not built around an optimum: feasible by a known interior point x0.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Dimensions d{10 + trial % 30, trial % 4, 10 + 2 * (trial % 25)};
    const Problem p = testing::random_feasible_qp(d, 1e2, rng);
    Solver s(d);
    const Result r = s.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << r.message;
    EXPECT_LE(residuals(p, s).max(), 1e-9) << "trial " << trial;
  }
}

TEST(Solver, InfeasibleInequalitiesAreDetected) {
  // x0 + x1 ≥ 3 with x ≤ 1
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.A << 1, 1;
  p.l << 3;
  p.ub.setConstant(1.0);
  Solver s({2, 0, 1});
  const Result r = s.solve(p);
  EXPECT_EQ(r.status, Status::PrimalInfeasible);
  EXPECT_TRUE(s.x().allFinite());
  EXPECT_STRNE(r.message, "");
}

TEST(Solver, InconsistentEqualitiesAreDetected) {
  Problem p({3, 2, 0});
  p.H.setIdentity();
  p.A_eq << 1, 1, 0, 2, 2, 0;
  p.b_eq << 1, 3;
  Solver s({3, 2, 0});
  EXPECT_EQ(s.solve(p).status, Status::PrimalInfeasible);
  p.b_eq << 1, 2;  // consistent: the redundant row is dropped and the solution is (½, ½, 0)
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_LT((s.x() - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 1e-12);
  EXPECT_LE(residuals(p, s).max(), 1e-12);
}

TEST(Solver, ZeroRowExcludingZeroIsInfeasible) {
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.l << 1;
  Solver s({2, 0, 1});
  EXPECT_EQ(s.solve(p).status, Status::PrimalInfeasible);
}

TEST(Solver, NegativeCurvatureIsNonConvex) {
  Problem p({2, 0, 0});
  p.H << 1, 0, 0, -1;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  Solver s({2, 0, 0});
  const Result r = s.solve(p);
  EXPECT_EQ(r.status, Status::NonConvex);
  EXPECT_TRUE(s.x().allFinite());
}

TEST(Solver, FailureAfterALargerProblemLeavesNoStaleWorkingSet) {
  std::mt19937 rng(8);
  Solver s({40, 10, 60});
  const testing::KnownQp big = testing::random_known_qp({40, 10, 60}, 10, 0.5, rng);
  ASSERT_EQ(s.solve(big.problem).status, Status::Optimal);
  ASSERT_GT(s.active_count(), 0);
  Problem small({3, 1, 1});
  small.H = -Eigen::Matrix3d::Identity();
  EXPECT_EQ(s.solve(small).status, Status::NonConvex);
  EXPECT_TRUE(s.x().allFinite());
  EXPECT_TRUE(s.y_eq().allFinite() && s.y_ineq().allFinite() && s.y_bounds().allFinite());
  small.H.setIdentity();
  small.l << 1;  // zero row excluding 0
  EXPECT_EQ(s.solve(small).status, Status::PrimalInfeasible);
  ASSERT_EQ(s.solve(big.problem).status, Status::Optimal);
  EXPECT_LT((s.x() - big.x).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(Solver, InvalidInputNamesTheCause) {
  Solver s({2, 0, 1});
  Problem p({2, 0, 1});
  p.H.setIdentity();
  p.g[1] = NAN;
  Result r = s.solve(p);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("g[1]"), std::string::npos) << r.message;
  p.g[1] = 0;
  p.l << 2;
  p.u << 1;
  r = s.solve(p);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("l[0]"), std::string::npos) << r.message;
  p.u << 3;
  p.H(1, 0) = INFINITY;
  EXPECT_EQ(s.solve(p).status, Status::InvalidInput);
  Problem big({3, 0, 0});
  big.H.setIdentity();
  r = s.solve(big);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("exceed"), std::string::npos) << r.message;
  Problem wrong({2, 0, 1});
  wrong.H.setIdentity();
  wrong.u.resize(3);
  EXPECT_EQ(s.solve(wrong).status, Status::InvalidInput);
}

TEST(Solver, NonFiniteConstraintEntriesAreNamed) {
  std::mt19937 rng(21);
  testing::KnownQp k = testing::random_known_qp({6, 2, 4}, 10, 0.4, rng);
  Problem& p = k.problem;
  Solver s({6, 2, 4});
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  const double a01 = p.A(0, 1);
  p.A(0, 1) = NAN;
  Result r = s.solve(p);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("A(0, 1)"), std::string::npos) << r.message;
  p.A(0, 1) = a01;
  const double e10 = p.A_eq(1, 0);
  p.A_eq(1, 0) = -INFINITY;
  r = s.solve(p);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("A_eq(1, 0)"), std::string::npos) << r.message;
  // repaired, the same solver solves it again (nothing stale kept from the failures)
  p.A_eq(1, 0) = e10;
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(Solver, ConstraintChangesAreDetectedWhateverTheFlags) {
  // UpdateAll with identical data keeps the working set (no iteration); a changed value or a
  // changed sparsity pattern of A is seen, and the warm solve agrees with a fresh solver
  std::mt19937 rng(22);
  const Dimensions d{30, 5, 40};
  testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.5, rng);
  Problem& p = k.problem;
  Solver s(d);
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  EXPECT_EQ(s.solve(p, UpdateAll).iterations, 0);
  auto agrees_with_fresh = [&](const char* what) {
    Solver fresh(d);
    ASSERT_EQ(fresh.solve(p).status, Status::Optimal) << what;
    const Result r = s.solve(p, UpdateAll);
    ASSERT_EQ(r.status, Status::Optimal) << what;
    EXPECT_LT((s.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-9) << what;
  };
  p.A(3, 5) = 0.0;  // one entry fewer in row 3
  agrees_with_fresh("pattern");
  p.A(3, 5) = 0.7;  // the same pattern as at first, another value
  agrees_with_fresh("value");
  p.A_eq(4, 29) *= 1.5;  // the very last entry of the equalities
  agrees_with_fresh("last equality entry");
}

TEST(Solver, IterationLimitOfOneIsReported) {
  std::mt19937 rng(3);
  const testing::KnownQp k = testing::random_known_qp({20, 0, 30}, 10, 0.5, rng);
  Settings st;
  st.max_iterations = 1;
  Solver s({20, 0, 30}, st);
  const Result r = s.solve(k.problem);
  EXPECT_EQ(r.status, Status::IterationLimit);
  EXPECT_TRUE(s.x().allFinite());
}

TEST(Solver, DegenerateVertexWithDependentActiveRows) {
  // Three lines through (1, 1) in the plane, all active at the optimum of ½‖x - (3,3)‖²:
  // x0 ≤ 1, x1 ≤ 1, x0 + x1 ≤ 2 (redundant), plus a duplicated row and a zero-width bound.
  Problem p({3, 0, 4});
  p.H.setIdentity();
  p.g << -3, -3, -3;
  p.A << 1, 0, 0, 0, 1, 0, 1, 1, 0, 1, 1, 0;
  p.u << 1, 1, 2, 2;
  p.lb[2] = p.ub[2] = 0.5;  // zero-width bound fixes x2
  Solver s({3, 0, 4});
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_LT((s.x() - Eigen::Vector3d(1, 1, 0.5)).norm(), 1e-12);
  EXPECT_LE(residuals(p, s).max(), 1e-12);
}

TEST(Solver, ManyRedundantRowsAndFixedVariables) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 20;
  Problem p({n, 4, 60});
  p.H = testing::random_spd(n, 10, rng);
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 5 * N(rng); });
  Eigen::MatrixXd base = Eigen::MatrixXd::NullaryExpr(20, n, [&] { return N(rng); });
  for (int i = 0; i < 60; ++i) p.A.row(i) = (1.0 + i / 20) * base.row(i % 20);  // 3x repeated
  p.u.setConstant(0.1);
  for (int i = 0; i < 60; ++i) p.u[i] *= 1.0 + i / 20;
  p.A_eq.topRows(2) = Eigen::MatrixXd::NullaryExpr(2, n, [&] { return N(rng); });
  p.A_eq.row(2) = p.A_eq.row(0) + p.A_eq.row(1);  // dependent, consistent
  p.A_eq.row(3) = 2 * p.A_eq.row(0);
  p.b_eq << 0.1, 0.2, 0.3, 0.2;
  p.lb.head(3).setConstant(0.05);
  p.ub.head(3).setConstant(0.05);
  Solver s({n, 4, 60});
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_LE(residuals(p, s).max(), 1e-9);
}

TEST(Solver, WarmStartGivesTheSameSolutionInFewerIterations) {
  std::mt19937 rng(9);
  const Dimensions d{60, 10, 80};
  testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.5, rng);
  Solver s(d);
  const Result cold = s.solve(k.problem);
  ASSERT_EQ(cold.status, Status::Optimal);
  ASSERT_GT(cold.iterations, 5);
  // a nearby problem: shifted linear term, as a controller sees from one cycle to the next
  Problem& p = k.problem;
  p.g += 1e-3 * Eigen::VectorXd::Ones(d.n);
  Solver fresh(d);
  const Result ref = fresh.solve(p);
  const Result warm = s.solve(p, UpdateVectors);
  ASSERT_EQ(warm.status, Status::Optimal);
  EXPECT_LT(warm.iterations, ref.iterations);
  EXPECT_LT((s.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-9);
  // warm start with a full update (H re-factorised, working set rebuilt) agrees too
  const Result warm_full = s.solve(p);
  EXPECT_LE(warm_full.iterations, 1);
  EXPECT_LT((s.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-9);
  s.reset_working_set();
  EXPECT_EQ(s.solve(p).iterations, ref.iterations);
}

TEST(Solver, HandSetWorkingSetIsUsed) {
  Problem p({4, 0, 0});
  p.H.setIdentity();
  p.g << -2, 2, -0.5, 0;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  Solver s({4, 0, 0});
  s.set_bound_state(0, RowState::Upper);
  s.set_bound_state(1, RowState::Lower);
  s.set_bound_state(2, RowState::Upper);  // wrong guess: must be dropped
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_LT((s.x() - Eigen::Vector4d(1, -1, 0.5, 0)).norm(), 1e-13);
  EXPECT_EQ(s.bound_state(2), RowState::Inactive);
  EXPECT_EQ(s.active_count(), 2);
}

TEST(Solver, HandSetStatesAfterASolveAgreeWithAColdSolve) {
  // a caller reloading every state each cycle (the whole-body QP's force elimination): states
  // equal to the solver's own keep its working set, changed ones are rebuilt from; both must
  // give the cold solve's optimum of the next, nearby problem
  std::mt19937 rng(31);
  const Dimensions d{40, 8, 50};
  testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.5, rng);
  Problem& p = k.problem;
  Solver s(d);
  ASSERT_EQ(s.solve(p).status, Status::Optimal);
  for (int step = 0; step < 4; ++step) {
    for (int i = 0; i < d.n_ineq; ++i) s.set_ineq_state(i, s.ineq_state(i));
    for (int i = 0; i < d.n; ++i) s.set_bound_state(i, s.bound_state(i));
    if (step % 2 == 1) {  // one state changed by hand: a wrong guess to be corrected
      for (int i = 0; i < d.n; ++i)
        if (s.bound_state(i) == RowState::Inactive && std::isfinite(p.ub[i])) {
          s.set_bound_state(i, RowState::Upper);
          break;
        }
    }
    p.g += 1e-3 * Eigen::VectorXd::LinSpaced(d.n, -1.0, 1.0);
    const Result warm = s.solve(p, UpdateVectors);
    ASSERT_EQ(warm.status, Status::Optimal) << "step " << step;
    Solver cold(d);
    ASSERT_EQ(cold.solve(p).status, Status::Optimal);
    EXPECT_LT((s.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9) << "step " << step;
    EXPECT_LE(kkt_residuals(p, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds()).max(), 1e-9);
    for (int i = 0; i < d.n; ++i) EXPECT_EQ(s.bound_state(i), cold.bound_state(i)) << i;
  }
}

TEST(Solver, SemidefiniteLinearProgramReachesAVertex) {
  // min -x0 - 2x1 s.t. x0 + x1 ≤ 4, x0 + 3x1 ≤ 6, x ≥ 0: optimum (3, 1), objective -5
  Problem p({2, 0, 2});
  p.g << -1, -2;
  p.A << 1, 1, 1, 3;
  p.u << 4, 6;
  p.lb.setZero();
  Solver s({2, 0, 2});
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_LT((s.x() - Eigen::Vector2d(3, 1)).norm(), 1e-8);
  EXPECT_NEAR(r.objective, -5.0, 1e-8);
  EXPECT_LE(residuals(p, s).max(), 1e-9);
}

TEST(Solver, SemidefiniteQuadratic) {
  // min ½(x0 + x1)² - x0 s.t. 0 ≤ x ≤ 1: optimum x0 = 1, x1 = 0
  Problem p({2, 0, 0});
  p.H << 1, 1, 1, 1;
  p.g << -1, 0;
  p.lb.setZero();
  p.ub.setOnes();
  Solver s({2, 0, 0});
  const Result r = s.solve(p);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_LT((s.x() - Eigen::Vector2d(1, 0)).norm(), 1e-8);
  EXPECT_LE(residuals(p, s).max(), 1e-9);
}

TEST(Solver, UnboundedLinearProgram) {
  Problem p({2, 0, 1});
  p.g << -1, 0;
  p.A << 1, -1;
  p.u << 0;  // x0 ≤ x1, both free: unbounded along (1, 1)
  Solver s({2, 0, 1});
  const Result r = s.solve(p);
  EXPECT_EQ(r.status, Status::Unbounded) << r.message;
  EXPECT_TRUE(s.x().allFinite());
}

TEST(Solver, SmallerProblemsThanTheMaximum) {
  std::mt19937 rng(21);
  Solver s({50, 10, 80});
  for (const Dimensions& d :
       {Dimensions{50, 10, 80}, Dimensions{12, 2, 20}, Dimensions{30, 0, 5}}) {
    const testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.4, rng);
    ASSERT_EQ(s.solve(k.problem).status, Status::Optimal);
    EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>(), 1e-8);
  }
}

}  // namespace
}  // namespace corniche::qp
