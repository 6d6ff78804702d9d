// Tests of the block-diagonal path (detail/blocks): the partition found from H's zero pattern
// (with or without a dense border: arrowhead Hessians),
// the block factor and solves against Eigen's dense Cholesky, and the solver on block-diagonal
// Hessians with rows confined to one block (the whole-body shape) against optima known by
// construction and analytic ones.
#include "control/qp/detail/blocks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "control/qp/solver.hpp"
#include "tests/control/qp/random_qp.hpp"

namespace corniche::qp {
namespace {

using detail::Blocks;

void expect_segment(const Blocks& b, int k, int begin, int end, bool diagonal) {
  ASSERT_LT(k, b.segment_count());
  EXPECT_EQ(b.segment(k).begin, begin) << "segment " << k;
  EXPECT_EQ(b.segment(k).end, end) << "segment " << k;
  EXPECT_EQ(b.segment(k).diagonal, diagonal) << "segment " << k;
}

TEST(Blocks, FindsTheFinestContiguousPartition) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(10, 10);
  S(1, 0) = S(0, 1) = 0.5;  // [0, 3) coupled through rows 1 and 2
  S(2, 0) = S(0, 2) = 0.1;
  S(6, 5) = S(5, 6) = 0.2;  // [5, 7)
  S(9, 7) = S(7, 9) = 0.3;  // [7, 10) one block although S(8, 7) = 0
  S(0, 9) = 7.0;            // upper triangle: never read
  Blocks b(10);
  b.find(S);
  ASSERT_EQ(b.segment_count(), 4);
  expect_segment(b, 0, 0, 3, false);
  expect_segment(b, 1, 3, 5, true);
  expect_segment(b, 2, 5, 7, false);
  expect_segment(b, 3, 7, 10, false);
  const int ends[10] = {3, 3, 3, 4, 5, 7, 7, 10, 10, 10};
  for (int j = 0; j < 10; ++j) EXPECT_EQ(b.block_end(j), ends[j]) << "j = " << j;
  EXPECT_EQ(b.segment_of(4), 1);
  EXPECT_EQ(b.segment_of(8), 3);

  S(9, 0) = 1e-300;  // the first column reaches the last row: one dense block
  b.find(S);
  ASSERT_EQ(b.segment_count(), 1);
  expect_segment(b, 0, 0, 10, false);

  b.find(Eigen::MatrixXd::Zero(6, 6));  // no coupling at all: one diagonal run
  ASSERT_EQ(b.segment_count(), 1);
  expect_segment(b, 0, 0, 6, true);
}

// Block-diagonal SPD of size 12: [0, 5) dense, [5, 8) diagonal, [8, 10) dense, [10, 12) diag.
Eigen::MatrixXd block_spd(std::mt19937& rng) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(12, 12);
  S.block(0, 0, 5, 5) = testing::random_spd(5, 1e2, rng);
  S.block(8, 8, 2, 2) = testing::random_spd(2, 10, rng);
  for (int i : {5, 6, 7, 10, 11}) S(i, i) = 0.5 + i;
  return S;
}

TEST(Blocks, FactorAndSolvesMatchTheDenseCholesky) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd S = block_spd(rng);
  Blocks b(12);
  b.find(S);
  ASSERT_EQ(b.segment_count(), 4);
  Eigen::MatrixXd L = S;
  ASSERT_EQ(b.cholesky(L), -1);
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd L_ref = llt.matrixL();
  EXPECT_LT((Eigen::MatrixXd(L.triangularView<Eigen::Lower>()) - L_ref).norm(), 1e-12);

  // a row supported on [6, 8] (a diagonal entry and the dense block [8, 10)): its L⁻¹a lives
  // on [6, 10) and nothing past block_end(8) = 10 is touched
  Eigen::VectorXd a = Eigen::VectorXd::Zero(12);
  a.segment(6, 3) << 1.0, -2.0, 0.5;
  const Eigen::VectorXd m_ref = L_ref.triangularView<Eigen::Lower>().solve(a);
  Eigen::VectorXd m = a;
  m.tail(2).setConstant(42.0);  // sentinel beyond the support
  b.forward(L, m.data(), 6, b.block_end(8));
  EXPECT_LT((m.segment(6, 4) - m_ref.segment(6, 4)).norm(), 1e-13);
  EXPECT_LT(m_ref.head(6).norm() + m_ref.tail(2).norm(), 1e-300);
  EXPECT_EQ(m[10], 42.0);
  EXPECT_EQ(m[11], 42.0);

  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(12, -1.0, 2.0);
  Eigen::VectorXd z = y;
  b.backward(L, z);
  EXPECT_LT((z - L_ref.transpose().triangularView<Eigen::Upper>().solve(y)).norm(), 1e-12);
}

TEST(Blocks, ReportsTheIndexOfANonPositivePivot) {
  std::mt19937 rng(6);
  Eigen::MatrixXd S = block_spd(rng);
  Blocks b(12);
  S(6, 6) = -1.0;  // in the diagonal run
  b.find(S);
  Eigen::MatrixXd L = S;
  EXPECT_EQ(b.cholesky(L), 6);
  S(6, 6) = 1.0;
  S(9, 8) = S(8, 9) = 2.0 * std::sqrt(S(8, 8) * S(9, 9));  // the dense block [8, 10) indefinite
  b.find(S);
  L = S;
  EXPECT_EQ(b.cholesky(L), 9);
}

// Whole-body shape: a dense block on the first nv variables (accelerations), 3 x 3 blocks or a
// diagonal on the rest (forces); inequality rows on one force point (3 columns) or on the
// accelerations; equality rows on everything (dynamics) or on the accelerations (contacts).
void whole_body_shape(Problem& p, int nv, bool force_blocks, std::mt19937& rng) {
  const int n = static_cast<int>(p.H.rows()), nf = n - nv;
  p.H.setZero();
  p.H.topLeftCorner(nv, nv) = testing::random_spd(nv, 1e2, rng);
  for (int c = 0; c + 3 <= nf; c += 3)
    p.H.block(nv + c, nv + c, 3, 3) =
        force_blocks ? testing::random_spd(3, 10, rng)
                     : Eigen::MatrixXd(Eigen::Vector3d(1e-2, 2e-2, 3e-2).asDiagonal());
  for (int c = nf - nf % 3; c < nf; ++c) p.H(nv + c, nv + c) = 0.5;
  std::uniform_int_distribution<int> point(0, nf / 3 - 1);
  for (int i = 0; i < p.A.rows(); ++i) {
    const Eigen::RowVectorXd row = p.A.row(i);
    p.A.row(i).setZero();
    if (i % 4 == 3)
      p.A.row(i).head(nv) = row.head(nv);
    else {
      const int f = nv + 3 * point(rng);
      p.A.row(i).segment(f, 3) = row.segment(f, 3);
    }
  }
  for (int i = 0; i < p.A_eq.rows(); ++i)
    if (i % 3 != 0) p.A_eq.row(i).tail(nf).setZero();
}

TEST(Solver, BlockDiagonalHessiansMatchTheirConstructedOptimum) {
  // one solver (warm start on) through dense and block-diagonal Hessians in turn: the block
  // structure and the supports of the working set must follow every change of H
  std::mt19937 rng(13);
  const Dimensions dims[] = {{100, 36, 100}, {60, 20, 60}, {30, 6, 40}};
  for (const Dimensions& d : dims) {
    Solver s(d);
    for (int trial = 0; trial < 9; ++trial) {
      const int kind = trial % 3;  // 0 dense H, 1 diagonal force part, 2 3 x 3 force blocks
      const int nv = d.n * 2 / 5;
      const testing::KnownQp k = testing::random_known_qp(d, 1e2, 0.4, rng, [&](Problem& p) {
        if (kind > 0) whole_body_shape(p, nv, kind == 2, rng);
      });
      const Result r = s.solve(k.problem);
      ASSERT_EQ(r.status, Status::Optimal)
          << "n=" << d.n << " trial " << trial << ": " << r.message;
      const double scale = 1.0 + k.x.lpNorm<Eigen::Infinity>();
      EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>() / scale, 1e-8) << "n=" << d.n;
      // H is positive definite, so x is unique; the multipliers are not when more than three
      // rows of one force point are active (then the KKT certificate below stands for them)
      if (kind == 0) {
        EXPECT_LT((s.y_ineq() - k.y_ineq).lpNorm<Eigen::Infinity>(), 1e-7);
        EXPECT_LT((s.y_eq() - k.y_eq).lpNorm<Eigen::Infinity>(), 1e-7);
      }
      const KktResiduals kkt = kkt_residuals(k.problem, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds());
      EXPECT_LE(kkt.max(), 1e-9) << "n=" << d.n << " trial " << trial;
      // the same problem again, warm: no working-set change
      const Result again = s.solve(k.problem, UpdateVectors);
      ASSERT_EQ(again.status, Status::Optimal);
      EXPECT_EQ(again.iterations, 0);
      EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>() / scale, 1e-8);
    }
  }
}

// Arrowhead SPD (bordered block diagonal) of size 14: leading [0, 4) dense, [4, 7) diagonal,
// [7, 9) dense but not coupled to the border, border [9, 14) dense and coupled to [0, 7).
Eigen::MatrixXd arrowhead_spd(std::mt19937& rng) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(14, 14);
  S.block(0, 0, 4, 4) = testing::random_spd(4, 1e2, rng);
  for (int i = 4; i < 7; ++i) S(i, i) = 0.5 + i;
  S.block(7, 7, 2, 2) = testing::random_spd(2, 10, rng);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(5, 9);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 7; ++j) C(i, j) = nd(rng);
  S.block(9, 0, 5, 9) = C;
  S.block(0, 9, 9, 5) = C.transpose();
  // border block = SPD + C B⁻¹ Cᵀ: S is then SPD (its Schur complement is the SPD part)
  const Eigen::MatrixXd B = S.topLeftCorner(9, 9);
  S.block(9, 9, 5, 5) = testing::random_spd(5, 1e2, rng) + C * B.llt().solve(C.transpose());
  return S;
}

TEST(Blocks, BorderedFactorAndSolvesMatchTheDenseCholesky) {
  std::mt19937 rng(8);
  const Eigen::MatrixXd S = arrowhead_spd(rng);
  Blocks b(14);
  b.find(S);  // no border: the coupling makes it one dense block
  ASSERT_EQ(b.segment_count(), 1);
  b.find(S, 5);
  ASSERT_EQ(b.segment_count(), 4);
  expect_segment(b, 0, 0, 4, false);
  expect_segment(b, 1, 4, 7, true);
  expect_segment(b, 2, 7, 9, false);
  expect_segment(b, 3, 9, 14, false);
  EXPECT_EQ(b.border(), 9);
  EXPECT_TRUE(b.coupled(0));
  EXPECT_TRUE(b.coupled(1));
  EXPECT_FALSE(b.coupled(2));
  const int ends[14] = {14, 14, 14, 14, 14, 14, 14, 9, 9, 14, 14, 14, 14, 14};
  for (int j = 0; j < 14; ++j) EXPECT_EQ(b.block_end(j), ends[j]) << "j = " << j;

  Eigen::MatrixXd L = S;
  ASSERT_EQ(b.cholesky(L), -1);
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd L_ref = llt.matrixL();  // no fill between the leading blocks
  EXPECT_LT((Eigen::MatrixXd(L.triangularView<Eigen::Lower>()) - L_ref).norm(), 1e-12);

  // rows starting in the diagonal run, in the uncoupled block, in the border
  for (const int lo : {5, 7, 10}) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(14);
    for (int i = lo; i < 14; i += 2) a[i] = 1.0 + 0.1 * i;
    if (lo == 7) a.tail(7).setZero(), a[7] = 1.0, a[8] = -0.5;  // [7, 9) only
    const int hi = b.block_end(lo == 7 ? 8 : 13);
    const Eigen::VectorXd m_ref = L_ref.triangularView<Eigen::Lower>().solve(a);
    Eigen::VectorXd m = a;
    if (hi < 14) m.tail(14 - hi).setConstant(42.0);  // sentinel beyond the support
    b.forward(L, m.data(), lo, hi);
    EXPECT_LT((m.segment(lo, hi - lo) - m_ref.segment(lo, hi - lo)).norm(), 1e-12) << lo;
    EXPECT_LT(m_ref.head(lo).norm() + m_ref.tail(14 - hi).norm(), 1e-300) << lo;
    if (hi < 14) {
      EXPECT_EQ(m[13], 42.0);
    }
  }
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(14, -1.0, 2.0);
  Eigen::VectorXd z = y;
  b.backward(L, z);
  EXPECT_LT((z - L_ref.transpose().triangularView<Eigen::Upper>().solve(y)).norm(), 1e-12);

  Eigen::MatrixXd bad = S;
  bad(12, 12) = -1.0;  // a border pivot fails after the leading blocks
  b.find(bad, 5);
  EXPECT_EQ(b.cholesky(bad), 12);
}

// Whole-body shape with the forces first (the reduced QP's order): 3 x 3 force blocks, the
// first half of them coupled to the trailing dense acceleration block, the rest not.
void arrowhead_shape(Problem& p, int nacc, std::mt19937& rng) {
  const int n = static_cast<int>(p.H.rows()), nf = n - nacc;
  p.H = testing::random_arrowhead_spd(n, nacc, nf / 2, rng);
  // contact-like rows on the accelerations only, force rows on one force point
  std::uniform_int_distribution<int> point(0, nf / 3 - 1);
  for (int i = 0; i < p.A.rows(); ++i) {
    const Eigen::RowVectorXd row = p.A.row(i);
    p.A.row(i).setZero();
    if (i % 4 == 3)
      p.A.row(i).tail(nacc) = row.tail(nacc);
    else {
      const int f = 3 * point(rng);
      p.A.row(i).segment(f, 3) = row.segment(f, 3);
    }
  }
  for (int i = 0; i < p.A_eq.rows(); ++i)
    if (i % 3 != 0) p.A_eq.row(i).head(nf).setZero();
}

TEST(Solver, ArrowheadHessiansMatchTheirConstructedOptimumWithAndWithoutTheBorder) {
  // the same problems solved with the border hint (bordered factor) and without (one dense
  // block), alternating in one warm solver: both must reach the constructed optimum
  std::mt19937 rng(21);
  const Dimensions dims[] = {{100, 36, 60}, {60, 20, 40}};
  for (const Dimensions& d : dims) {
    Solver s(d);
    const int nacc = d.n * 2 / 5;
    for (int trial = 0; trial < 8; ++trial) {
      testing::KnownQp k = testing::random_known_qp(
          d, 1e2, 0.4, rng, [&](Problem& p) { arrowhead_shape(p, nacc, rng); });
      k.problem.dense_tail = trial % 2 == 0 ? nacc : 0;
      const Result r = s.solve(k.problem);
      ASSERT_EQ(r.status, Status::Optimal)
          << "n=" << d.n << " trial " << trial << ": " << r.message;
      const double scale = 1.0 + k.x.lpNorm<Eigen::Infinity>();
      EXPECT_LT((s.x() - k.x).lpNorm<Eigen::Infinity>() / scale, 1e-8) << "n=" << d.n;
      EXPECT_LE(kkt_residuals(k.problem, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds()).max(), 1e-9)
          << "n=" << d.n << " trial " << trial;
      const Result again = s.solve(k.problem, UpdateVectors);
      ASSERT_EQ(again.status, Status::Optimal);
      EXPECT_EQ(again.iterations, 0);
    }
  }
}

// Rows across two force blocks, one coupled to the dense border and one not, the uncoupled one
// last (a force row the whole-body QP does not build, but any caller may): L⁻¹a carries the
// coupled block's part into the border, so the row's support ends at n, not at the end of the
// block holding its last non-zero. Every other inequality row and one equality row are of this
// kind; the rest as arrowhead_shape.
void straddling_rows(Problem& p, int nacc, std::mt19937& rng) {
  arrowhead_shape(p, nacc, rng);
  const int n = static_cast<int>(p.H.rows()), nf = n - nacc, points = nf / 3;
  std::normal_distribution<double> nd;
  std::uniform_int_distribution<int> coupled(0, points / 2 - 1), free(points / 2, points - 1);
  auto straddle = [&](Eigen::MatrixXd& M, int i) {
    M.row(i).setZero();
    const int a = 3 * coupled(rng), b = 3 * free(rng);
    for (int k = 0; k < 3; ++k) M(i, a + k) = nd(rng), M(i, b + k) = nd(rng);
  };
  for (int i = 0; i < p.A.rows(); i += 2) straddle(p.A, i);
  if (p.A_eq.rows() > 1) straddle(p.A_eq, 1);
}

TEST(Solver, RowsStraddlingACoupledAndAnUncoupledForceBlockReachTheirOptimum) {
  // n = 30: 6 force points (3 x 3 blocks, the first 3 coupled to the 12 accelerations)
  std::mt19937 rng(77);
  const Dimensions d{30, 4, 16};
  const int nacc = 12;
  Solver bordered(d), dense(d);
  int straddling_active = 0;
  for (int trial = 0; trial < 10; ++trial) {
    testing::KnownQp k = testing::random_known_qp(
        d, 1e2, 0.6, rng, [&](Problem& p) { straddling_rows(p, nacc, rng); });
    k.problem.dense_tail = nacc;
    const Result r = bordered.solve(k.problem);
    ASSERT_EQ(r.status, Status::Optimal) << "trial " << trial << ": " << r.message;
    const double scale = 1.0 + k.x.lpNorm<Eigen::Infinity>();
    EXPECT_LT((bordered.x() - k.x).lpNorm<Eigen::Infinity>() / scale, 1e-8) << "trial " << trial;
    EXPECT_LE(kkt_residuals(k.problem, bordered.x(), bordered.y_eq(), bordered.y_ineq(),
                            bordered.y_bounds())
                  .max(),
              1e-9)
        << "trial " << trial;
    // the same problem as one dense block (no structure used): the same point
    k.problem.dense_tail = 0;
    ASSERT_EQ(dense.solve(k.problem).status, Status::Optimal);
    EXPECT_LT((bordered.x() - dense.x()).lpNorm<Eigen::Infinity>() / scale, 1e-9);
    for (int i = 0; i < d.n_ineq; i += 2) straddling_active += k.y_ineq[i] != 0.0;
  }
  EXPECT_GT(straddling_active, 10);  // the rows in question are in the working sets
}

TEST(Solver, BlockDiagonalHessianWithANegativeOrZeroBlock) {
  // H = blockdiag(SPD 4 x 4, -1): non-convex, found in the diagonal run
  std::mt19937 rng(3);
  Problem p({5, 0, 0});
  p.H.setZero();
  p.H.topLeftCorner(4, 4) = testing::random_spd(4, 10, rng);
  p.H(4, 4) = -1.0;
  p.lb.setConstant(-1.0);
  p.ub.setConstant(1.0);
  Solver s({5, 1, 2});
  EXPECT_EQ(s.solve(p).status, Status::NonConvex);
  EXPECT_TRUE(s.x().allFinite());

  // H = blockdiag(SPD 4 x 4, 0, 0) with g = (c, 1, -2): the linear part is decoupled, so
  // x₄ = lb, x₅ = ub, and the quadratic part is the clamp-free minimiser -H₁⁻¹c (bounds loose)
  Problem q({6, 0, 0});
  q.H.setZero();
  q.H.topLeftCorner(4, 4) = testing::random_spd(4, 10, rng);
  q.g << 0.1, -0.2, 0.3, 0.05, 1.0, -2.0;
  q.lb.setConstant(-100.0);
  q.ub.setConstant(100.0);
  q.lb[4] = -3.0;
  q.ub[5] = 7.0;
  Solver t({6, 0, 0});
  const Result r = t.solve(q);
  ASSERT_EQ(r.status, Status::Optimal) << r.message;
  const Eigen::Vector4d x_quad = -q.H.topLeftCorner(4, 4).llt().solve(q.g.head(4));
  EXPECT_LT((t.x().head(4) - x_quad).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(t.x()[4], -3.0, 1e-9);
  EXPECT_NEAR(t.x()[5], 7.0, 1e-9);
  EXPECT_NEAR(t.y_bounds()[4], -1.0, 1e-9);
  EXPECT_NEAR(t.y_bounds()[5], 2.0, 1e-9);
  EXPECT_LE(kkt_residuals(q, t.x(), t.y_eq(), t.y_ineq(), t.y_bounds()).max(), 1e-9);
}

// The working set rebuilt at once (Settings::blocked_rebuild: blocked triangular solve, Gram
// product and LDLᵀ) against row-by-row appends, on arrowhead and dense problems whose H
// changes each step (so each solve rebuilds from the last working set), with a duplicated
// equality (dependent: the blocked rebuild falls back) and a duplicated active inequality set
// active by hand (dependent: dropped). Both solvers must keep the same rows and agree to
// rounding; KKT residuals certify each.
TEST(Solver, BlockedRebuildKeepsTheRowsAndTheSolutionOfRowByRowAppends) {
  std::mt19937 rng(5);
  const Dimensions dims[] = {{100, 36, 60}, {60, 20, 40}, {40, 8, 30}};
  int dependent_ineq = 0;
  for (const Dimensions& d : dims) {
    for (int trial = 0; trial < 6; ++trial) {
      const int nacc = d.n * 2 / 5;
      testing::KnownQp k = testing::random_known_qp(
          d, 1e2, 0.5, rng, [&](Problem& p) { arrowhead_shape(p, nacc, rng); });
      Problem& p = k.problem;
      p.dense_tail = trial % 3 == 2 ? 0 : nacc;
      if (trial % 3 == 1) {  // a dependent equality: row 1 repeats row 0
        p.A_eq.row(1) = p.A_eq.row(0);
        p.b_eq[1] = p.b_eq[0];
      }
      Settings blocked, rows;
      blocked.blocked_rebuild = true;
      rows.blocked_rebuild = false;
      Solver a(d, blocked), b(d, rows);
      ASSERT_EQ(a.solve(p).status, Status::Optimal);
      ASSERT_EQ(b.solve(p).status, Status::Optimal);
      const Eigen::MatrixXd H0 = p.H;
      for (int step = 1; step <= 4; ++step) {
        p.H = H0 * (1.0 + 0.05 * step);  // a new factor: both rebuild from their working set
        p.g *= 1.0 + 0.01 * step;
        if (step == 3) {  // an active row repeated by hand in both warm starts
          for (int i = 0; i + 1 < d.n_ineq; ++i) {
            if (a.ineq_state(i) == RowState::Inactive) continue;
            p.A.row(i + 1) = p.A.row(i);
            p.l[i + 1] = p.l[i];
            p.u[i + 1] = p.u[i];
            for (Solver* s : {&a, &b}) {
              s->set_ineq_state(i, a.ineq_state(i));
              s->set_ineq_state(i + 1, a.ineq_state(i));
            }
            ++dependent_ineq;
            break;
          }
        }
        const Result ra = a.solve(p), rb = b.solve(p);
        ASSERT_EQ(ra.status, Status::Optimal) << ra.message;
        ASSERT_EQ(rb.status, Status::Optimal) << rb.message;
        EXPECT_EQ(ra.iterations, rb.iterations) << "n=" << d.n << " trial " << trial;
        const double scale = 1.0 + b.x().lpNorm<Eigen::Infinity>();
        EXPECT_LT((a.x() - b.x()).lpNorm<Eigen::Infinity>() / scale, 1e-10)
            << "n=" << d.n << " trial " << trial << " step " << step;
        for (int i = 0; i < d.n_ineq; ++i) EXPECT_EQ(a.ineq_state(i), b.ineq_state(i));
        for (int i = 0; i < d.n; ++i) EXPECT_EQ(a.bound_state(i), b.bound_state(i));
        EXPECT_LE(kkt_residuals(p, a.x(), a.y_eq(), a.y_ineq(), a.y_bounds()).max(), 1e-9);
      }
    }
  }
  EXPECT_GT(dependent_ineq, 0);
}

}  // namespace
}  // namespace corniche::qp
