// Random QPs whose solution is known by construction (DAQP's generate_test_QP idea): pick x*,
// the active set and multipliers of the right signs, then derive g from stationarity.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <random>

#include "control/qp/solver.hpp"

namespace corniche::qp::testing {

struct KnownQp {
  Problem problem;
  Eigen::VectorXd x, y_eq, y_ineq, y_bounds;  // the optimum and its multipliers
};

/// Symmetric positive definite (n x n) with condition number `cond` (eigenvalues log-spaced).
inline Eigen::MatrixXd random_spd(int n, double cond, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n * n; ++i) G.data()[i] = N(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev[i] = std::pow(cond, n > 1 ? double(i) / (n - 1) : 0.0);
  Eigen::MatrixXd H = Q * ev.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

/// Arrowhead SPD (n x n, the whole-body QP's reduced shape): 3 x 3 SPD blocks on the first
/// nf = n − nacc indices (a 1 x 1 diagonal for the remainder), the first `coupled` of them
/// coupled to a dense trailing block of nacc, which is SPD plus the coupling's Schur term (so
/// the whole is SPD).
inline Eigen::MatrixXd random_arrowhead_spd(int n, int nacc, int coupled, std::mt19937& rng) {
  const int nf = n - nacc;
  std::normal_distribution<double> nd;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c + 3 <= nf; c += 3) H.block(c, c, 3, 3) = random_spd(3, 10, rng);
  for (int c = nf - nf % 3; c < nf; ++c) H(c, c) = 0.5;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(nacc, nf);
  for (int j = 0; j < coupled; ++j)
    for (int i = 0; i < nacc; ++i) C(i, j) = 0.3 * nd(rng);
  H.block(nf, 0, nacc, nf) = C;
  H.block(0, nf, nf, nacc) = C.transpose();
  const Eigen::MatrixXd B = H.topLeftCorner(nf, nf);
  H.bottomRightCorner(nacc, nacc) = random_spd(nacc, 1e2, rng) + C * B.llt().solve(C.transpose());
  return H;
}

/// A QP with a unique known optimum: about `active_fraction` of the rows and bounds active
/// (never more than n - n_eq active), strictly complementary multipliers.
/// `shape`, if given, may change H, A and A_eq (e.g. a block-diagonal H, sparse rows) before the
/// optimum is built.
inline KnownQp random_known_qp(const Dimensions& d, double cond, double active_fraction,
                               std::mt19937& rng,
                               const std::function<void(Problem&)>& shape = nullptr) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  KnownQp k{Problem(d), {}, {}, {}, {}};
  Problem& p = k.problem;
  p.H = random_spd(d.n, cond, rng);
  for (int i = 0; i < p.A.size(); ++i) p.A.data()[i] = N(rng);
  for (int i = 0; i < p.A_eq.size(); ++i) p.A_eq.data()[i] = N(rng);
  if (shape) shape(p);
  k.x = Eigen::VectorXd::NullaryExpr(d.n, [&] { return N(rng); });
  k.y_eq = Eigen::VectorXd::NullaryExpr(d.n_eq, [&] { return N(rng); });
  k.y_ineq = Eigen::VectorXd::Zero(d.n_ineq);
  k.y_bounds = Eigen::VectorXd::Zero(d.n);
  p.b_eq = p.A_eq * k.x;
  int budget = d.n - d.n_eq;
  const Eigen::VectorXd ax = p.A * k.x;
  auto pick = [&](double value, double& lo, double& hi, double& y) {
    const double r = U(rng);
    if (budget > 0 && r < active_fraction) {
      --budget;
      const double mag = 0.1 + U(rng);
      if (U(rng) < 0.5) {
        hi = value, lo = U(rng) < 0.3 ? -INFINITY : value - 0.5 - U(rng), y = mag;
      } else {
        lo = value, hi = U(rng) < 0.3 ? INFINITY : value + 0.5 + U(rng), y = -mag;
      }
    } else {
      lo = U(rng) < 0.2 ? -INFINITY : value - 0.1 - U(rng);
      hi = U(rng) < 0.2 ? INFINITY : value + 0.1 + U(rng);
      y = 0.0;
    }
  };
  for (int i = 0; i < d.n_ineq; ++i) pick(ax[i], p.l[i], p.u[i], k.y_ineq[i]);
  for (int i = 0; i < d.n; ++i) pick(k.x[i], p.lb[i], p.ub[i], k.y_bounds[i]);
  p.g = -(p.H * k.x + p.A_eq.transpose() * k.y_eq + p.A.transpose() * k.y_ineq + k.y_bounds);
  return k;
}

/// A feasible QP not built around its optimum: rows and bounds around a random point x0
/// (some one-sided, some absent), dense random A, A_eq, g.
inline Problem random_feasible_qp(const Dimensions& d, double cond, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Problem p(d);
  p.H = random_spd(d.n, cond, rng);
  p.g = Eigen::VectorXd::NullaryExpr(d.n, [&] { return 5 * N(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(d.n, [&] { return N(rng); });
  p.A = Eigen::MatrixXd::NullaryExpr(d.n_ineq, d.n, [&] { return N(rng); });
  p.A_eq = Eigen::MatrixXd::NullaryExpr(d.n_eq, d.n, [&] { return N(rng); });
  p.b_eq = p.A_eq * x0;
  const Eigen::VectorXd ax = p.A * x0;
  for (int i = 0; i < d.n_ineq; ++i) {
    p.l[i] = U(rng) < 0.3 ? -INFINITY : ax[i] - 0.5 * U(rng);
    p.u[i] = U(rng) < 0.3 ? INFINITY : ax[i] + 0.5 * U(rng);
  }
  for (int i = 0; i < d.n; ++i) {
    if (U(rng) < 0.5) p.lb[i] = x0[i] - U(rng);
    if (U(rng) < 0.5) p.ub[i] = x0[i] + U(rng);
  }
  return p;
}

}  // namespace corniche::qp::testing
