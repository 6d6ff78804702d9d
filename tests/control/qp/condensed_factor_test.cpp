// The Riccati factor of a condensed MPC Hessian (CondensedFactor) against the Hessian formed
// explicitly from the prediction matrix Ψ, and Solver::solve_factored against Solver::solve
// (dense Cholesky of the formed H) and the KKT certificate on MPC-shaped QPs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "control/qp/condensed_factor.hpp"
#include "control/qp/solver.hpp"

namespace corniche::qp {
namespace {

// A random time-varying MPC: K stages, nx states, nu controls, weights W_k (PSD, not diagonal)
// and R_k (SPD, not diagonal), plus an explicit H = Ψᵀ diag(W) Ψ + diag(R) formed from Ψ.
struct Mpc {
  Mpc(int K, int nx, int nu, std::mt19937& rng) : cf(K, nx, nu), H(K * nu, K * nu) {
    std::normal_distribution<double> N(0.0, 1.0);
    for (int k = 0; k < K; ++k) {
      cf.A[k] = Eigen::MatrixXd::Identity(nx, nx) +
                0.3 * Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return N(rng); });
      cf.B[k] = Eigen::MatrixXd::NullaryExpr(nx, nu, [&] { return N(rng); });
      const Eigen::MatrixXd w = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return N(rng); });
      cf.W[k] = w * w.transpose();
      const Eigen::MatrixXd r = Eigen::MatrixXd::NullaryExpr(nu, nu, [&] { return N(rng); });
      cf.R[k] = 1e-2 * (r * r.transpose() + Eigen::MatrixXd::Identity(nu, nu));
    }
    // Ψ: x_{k+1} = Σ_{i≤k} A_k ⋯ A_{i+1} B_i u_i
    Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(K * nx, K * nu);
    for (int k = 0; k < K; ++k)
      for (int i = 0; i <= k; ++i) {
        Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(nx, nx);
        for (int j = i + 1; j <= k; ++j) Phi = cf.A[j] * Phi;
        Psi.block(k * nx, i * nu, nx, nu) = Phi * cf.B[i];
      }
    Eigen::MatrixXd Wd = Eigen::MatrixXd::Zero(K * nx, K * nx);
    Eigen::MatrixXd Rd = Eigen::MatrixXd::Zero(K * nu, K * nu);
    for (int k = 0; k < K; ++k) {
      Wd.block(k * nx, k * nx, nx, nx) = cf.W[k];
      Rd.block(k * nu, k * nu, nu, nu) = cf.R[k];
    }
    H = Psi.transpose() * Wd * Psi + Rd;
    H = 0.5 * (H + H.transpose());
  }
  CondensedFactor cf;
  Eigen::MatrixXd H;
};

TEST(CondensedFactor, EqualsTheFormedHessian) {
  std::mt19937 rng(11);
  for (const auto& [K, nx, nu] : {std::tuple{1, 6, 12}, {5, 6, 12}, {12, 6, 24}, {8, 9, 6}}) {
    Mpc mpc(K, nx, nu, rng);
    const int n = K * nu;
    Eigen::MatrixXd F = Eigen::MatrixXd::Constant(n, n, NAN);
    ASSERT_EQ(mpc.cf.compute(F), -1);
    const Eigen::MatrixXd Fu = F.triangularView<Eigen::Upper>();
    EXPECT_TRUE(Fu.allFinite());
    EXPECT_GT(Fu.diagonal().minCoeff(), 0.0);
    const double err = (Fu * Fu.transpose() - mpc.H).cwiseAbs().maxCoeff();
    EXPECT_LE(err, 1e-11 * mpc.H.cwiseAbs().maxCoeff())
        << "K " << K << " nx " << nx << " nu " << nu;
  }
}

TEST(CondensedFactor, PackedLayoutOfPartlyActiveStages) {
  std::mt19937 rng(17);
  const int K = 7, nx = 6, nu = 12;
  Mpc mpc(K, nx, nu, rng);
  const int active[K] = {12, 6, 6, 12, 0, 12, 6};
  // inactive controls: no effect on the state, weight decoupled from the active ones
  for (int k = 0; k < K; ++k) {
    mpc.cf.active[k] = active[k];
    mpc.cf.B[k].rightCols(nu - active[k]).setZero();
    const Eigen::VectorXd d = mpc.cf.R[k].diagonal();
    mpc.cf.R[k].rightCols(nu - active[k]).setZero();
    mpc.cf.R[k].bottomRows(nu - active[k]).setZero();
    for (int j = active[k]; j < nu; ++j) mpc.cf.R[k](j, j) = d[j];
  }
  // H in the uniform layout from Ψ, then permuted to the packed layout
  Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(K * nx, K * nu);
  for (int k = 0; k < K; ++k)
    for (int i = 0; i <= k; ++i) {
      Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(nx, nx);
      for (int j = i + 1; j <= k; ++j) Phi = mpc.cf.A[j] * Phi;
      Psi.block(k * nx, i * nu, nx, nu) = Phi * mpc.cf.B[i];
    }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(K * nu, K * nu);
  for (int k = 0; k < K; ++k) {
    H += Psi.middleRows(k * nx, nx).transpose() * mpc.cf.W[k] * Psi.middleRows(k * nx, nx);
    H.block(k * nu, k * nu, nu, nu) += mpc.cf.R[k];
  }
  std::vector<int> packed(K * nu);
  int col = 0;
  for (int k = 0; k < K; ++k)
    for (int j = 0; j < active[k]; ++j) packed[k * nu + j] = col++;
  for (int k = 0; k < K; ++k)
    for (int j = active[k]; j < nu; ++j) packed[k * nu + j] = col++;
  Eigen::MatrixXd Hp(K * nu, K * nu);
  for (int r = 0; r < K * nu; ++r)
    for (int c = 0; c < K * nu; ++c) Hp(packed[r], packed[c]) = H(r, c);
  Eigen::MatrixXd F = Eigen::MatrixXd::Constant(K * nu, K * nu, 7.0);  // stale storage
  ASSERT_EQ(mpc.cf.compute(F), -1);
  const Eigen::MatrixXd Fu = F.triangularView<Eigen::Upper>();
  EXPECT_LE((Fu * Fu.transpose() - Hp).cwiseAbs().maxCoeff(), 1e-11 * Hp.cwiseAbs().maxCoeff());
}

TEST(CondensedFactor, ReportsAStageThatIsNotPositiveDefinite) {
  std::mt19937 rng(12);
  Mpc mpc(4, 6, 6, rng);
  mpc.cf.W[3].setZero();  // nothing weights u_3 but R_3
  mpc.cf.R[3] = -Eigen::MatrixXd::Identity(6, 6);
  Eigen::MatrixXd F(24, 24);
  EXPECT_EQ(mpc.cf.compute(F), 3);
}

// An MPC-shaped QP: friction-pyramid-like rows on each stage, one equality per stage, bounds.
Problem mpc_problem(const Mpc& mpc, std::mt19937& rng) {
  const int K = mpc.cf.stages(), nu = mpc.cf.controls(), n = K * nu;
  std::normal_distribution<double> N(0.0, 1.0);
  const int rows_per = 6;
  Problem p({n, K, K * rows_per});
  p.H = mpc.H;
  for (int i = 0; i < n; ++i) p.g[i] = 3.0 * N(rng);
  for (int k = 0; k < K; ++k) {
    for (int r = 0; r < rows_per; ++r) {
      const int row = k * rows_per + r;
      for (int c = 0; c < nu; ++c) p.A(row, k * nu + c) = (c + r) % 3 == 0 ? N(rng) : 0.0;
      p.u[row] = 0.2 + std::abs(N(rng));
      if (r % 2) p.l[row] = -p.u[row];
    }
    p.A_eq.block(k, k * nu, 1, nu).setOnes();
    p.b_eq[k] = 0.5 * N(rng);
  }
  for (int i = 0; i < n; ++i) {
    p.lb[i] = -0.5 - std::abs(N(rng));
    if (i % 4 == 0) p.ub[i] = 0.3;
  }
  return p;
}

TEST(SolveFactored, SameOptimumAsTheDenseSolve) {
  std::mt19937 rng(13);
  for (const auto& [K, nx, nu] : {std::tuple{6, 6, 12}, {20, 6, 12}, {10, 9, 18}}) {
    Mpc mpc(K, nx, nu, rng);
    const int n = K * nu;
    Eigen::MatrixXd F(n, n);
    ASSERT_EQ(mpc.cf.compute(F), -1);
    for (int trial = 0; trial < 3; ++trial) {
      const Problem p = mpc_problem(mpc, rng);
      Solver dense(p.dimensions()), structured(p.dimensions());
      const Result rd = dense.solve(p);
      const Result rs = structured.solve_factored(p, F, Triangle::Upper);
      ASSERT_EQ(rd.status, Status::Optimal) << rd.message;
      ASSERT_EQ(rs.status, Status::Optimal) << rs.message;
      const double scale = 1.0 + dense.x().lpNorm<Eigen::Infinity>();
      EXPECT_LE((structured.x() - dense.x()).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
      EXPECT_NEAR(rs.objective, rd.objective, 1e-9 * (1.0 + std::abs(rd.objective)));
      // independent certificate: KKT residuals of the factored solve on the formed H
      const KktResiduals kkt = kkt_residuals(p, structured.x(), structured.y_eq(),
                                             structured.y_ineq(), structured.y_bounds());
      EXPECT_LE(kkt.max(), 1e-9) << "stat " << kkt.stationarity << " primal "
                                 << kkt.primal_feasibility << " compl " << kkt.complementarity;
    }
  }
}

TEST(SolveFactored, LowerFactorAndWarmStartWithANewFactor) {
  std::mt19937 rng(14);
  Mpc a(10, 6, 12, rng), b(10, 6, 12, rng);
  const int n = 120;
  Eigen::MatrixXd Fa(n, n), Fb(n, n);
  ASSERT_EQ(a.cf.compute(Fa), -1);
  ASSERT_EQ(b.cf.compute(Fb), -1);
  Problem p = mpc_problem(a, rng);
  // a lower factor (here the dense Cholesky) gives the same as solve()
  const Eigen::MatrixXd La = Eigen::LLT<Eigen::MatrixXd>(a.H).matrixL();
  Solver ref(p.dimensions()), lower(p.dimensions());
  ASSERT_EQ(ref.solve(p).status, Status::Optimal);
  ASSERT_EQ(lower.solve_factored(p, La, Triangle::Lower).status, Status::Optimal);
  EXPECT_LE((lower.x() - ref.x()).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + ref.x().norm()));

  // warm: solve with Fa, then a new factor Fb (and its H) with new vectors: as a cold solve
  Solver warm(p.dimensions());
  ASSERT_EQ(warm.solve_factored(p, Fa, Triangle::Upper).status, Status::Optimal);
  const int cold_iterations = warm.solve_factored(p, Fa, Triangle::Upper, UpdateVectors).iterations;
  EXPECT_EQ(cold_iterations, 0);  // same problem again: the working set is already optimal
  p.H = b.H;
  p.g *= 0.9;
  const Result rw = warm.solve_factored(p, Fb, Triangle::Upper, UpdateHessian | UpdateVectors);
  Solver cold(p.dimensions());
  cold.settings().warm_start = false;
  const Result rc = cold.solve(p);
  ASSERT_EQ(rw.status, Status::Optimal);
  ASSERT_EQ(rc.status, Status::Optimal);
  EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + cold.x().norm()));
  EXPECT_LT(rw.iterations, rc.iterations);
  // switching back to solve() on the same solver re-factorises from p.H
  const Result rd = warm.solve(p, UpdateVectors);
  ASSERT_EQ(rd.status, Status::Optimal);
  EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + cold.x().norm()));
}

TEST(SolveFactored, InPlaceFactorGivesTheSameSolution) {
  std::mt19937 rng(16);
  Mpc mpc(12, 6, 12, rng);
  const int n = 144;
  Eigen::MatrixXd F(n, n);
  ASSERT_EQ(mpc.cf.compute(F), -1);
  Problem p = mpc_problem(mpc, rng);
  Solver copy(p.dimensions()), in_place(p.dimensions());
  ASSERT_EQ(copy.solve_factored(p, F, Triangle::Upper).status, Status::Optimal);
  ASSERT_EQ(mpc.cf.compute(in_place.factor_storage(n)), -1);
  const Result r = in_place.solve_factored_in_place(p, Triangle::Upper, UpdateHessian);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_EQ((in_place.x() - copy.x()).lpNorm<Eigen::Infinity>(), 0.0);
  // new vectors, same factor: kept (no rewrite), same answer as a fresh solve
  p.g *= -0.7;
  ASSERT_EQ(in_place.solve_factored_in_place(p, Triangle::Upper, UpdateVectors).status,
            Status::Optimal);
  Solver fresh(p.dimensions());
  ASSERT_EQ(fresh.solve(p).status, Status::Optimal);
  EXPECT_LE((in_place.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + fresh.x().norm()));
  // a NaN written in place ends with a failure status and a finite x
  auto L = in_place.factor_storage(n);
  ASSERT_EQ(mpc.cf.compute(L), -1);
  L(3, 100) = NAN;
  const Result bad = in_place.solve_factored_in_place(p, Triangle::Upper, UpdateVectors);
  EXPECT_NE(bad.status, Status::Optimal);
  EXPECT_TRUE(in_place.x().allFinite());
}

// An upper factor with a decoupled diagonal tail (padded variables): the solves skip the tail's
// triangle; rows on the tail and across it still give the dense solve's optimum.
TEST(SolveFactored, DecoupledDiagonalTail) {
  std::mt19937 rng(18);
  Mpc mpc(5, 6, 12, rng);
  const int n1 = 60, nt = 12, n = n1 + nt;
  Eigen::MatrixXd F1(n1, n1);
  ASSERT_EQ(mpc.cf.compute(F1), -1);
  const Problem p1 = mpc_problem(mpc, rng);
  Problem p({n, p1.dimensions().n_eq, p1.dimensions().n_ineq + 2});
  p.H.setZero();
  p.H.topLeftCorner(n1, n1) = mpc.H;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  F.topLeftCorner(n1, n1) = F1.triangularView<Eigen::Upper>();
  for (int j = n1; j < n; ++j) {
    F(j, j) = 0.5 + 0.1 * (j - n1);
    p.H(j, j) = F(j, j) * F(j, j);
  }
  p.g.head(n1) = p1.g;
  p.g.tail(nt).setConstant(2.0);  // pushes the tail variables onto their bounds
  p.lb.head(n1) = p1.lb;
  p.ub.head(n1) = p1.ub;
  p.lb.tail(nt).setConstant(-0.5);
  p.A_eq.leftCols(n1) = p1.A_eq;
  p.b_eq = p1.b_eq;
  const int ni = p1.dimensions().n_ineq;
  p.A.topLeftCorner(ni, n1) = p1.A;
  p.l.head(ni) = p1.l;
  p.u.head(ni) = p1.u;
  p.A(ni, 3) = 1.0, p.A(ni, n1 + 2) = 1.0, p.l[ni] = 0.2;  // across the tail boundary
  p.A(ni + 1, n1 + 5) = 1.0, p.A(ni + 1, n1 + 7) = -1.0, p.u[ni + 1] = -0.1;  // tail only
  Solver dense(p.dimensions()), structured(p.dimensions());
  ASSERT_EQ(dense.solve(p).status, Status::Optimal);
  const Result r = structured.solve_factored(p, F, Triangle::Upper);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  EXPECT_LE((structured.x() - dense.x()).lpNorm<Eigen::Infinity>(),
            1e-8 * (1.0 + dense.x().lpNorm<Eigen::Infinity>()));
  const KktResiduals kkt = kkt_residuals(p, structured.x(), structured.y_eq(), structured.y_ineq(),
                                         structured.y_bounds());
  EXPECT_LE(kkt.max(), 1e-9);
  EXPECT_NE(structured.y_ineq()[ni], 0.0);       // the crossing row is active
  EXPECT_LT(structured.y_bounds()[n - 1], 0.0);  // a tail bound is active
}

TEST(SolveFactored, RejectsABadFactor) {
  std::mt19937 rng(15);
  Mpc mpc(3, 6, 6, rng);
  Eigen::MatrixXd F(18, 18);
  ASSERT_EQ(mpc.cf.compute(F), -1);
  const Problem p = mpc_problem(mpc, rng);
  Solver s(p.dimensions());
  Eigen::MatrixXd bad = F;
  bad(2, 7) = NAN;
  Result r = s.solve_factored(p, bad, Triangle::Upper);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("column 7"), std::string::npos) << r.message;
  bad = F;
  bad(5, 5) = 0.0;
  r = s.solve_factored(p, bad, Triangle::Upper);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_NE(std::string(r.message).find("diagonal 5"), std::string::npos) << r.message;
  r = s.solve_factored(p, F.topLeftCorner(12, 12), Triangle::Upper);
  EXPECT_EQ(r.status, Status::InvalidInput);
  // the lower triangle of the upper factor is garbage: it must not be read
  Eigen::MatrixXd junk = F;
  junk.triangularView<Eigen::StrictlyLower>().setConstant(NAN);
  r = s.solve_factored(p, junk, Triangle::Upper);
  EXPECT_EQ(r.status, Status::Optimal) << r.message;
}

}  // namespace
}  // namespace corniche::qp
