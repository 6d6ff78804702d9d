#include "bench/control/qp/problems.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace corniche::qp::bench {
namespace {

constexpr double kInf = INFINITY;

Eigen::MatrixXd gaussian(int r, int c, std::mt19937& rng, double s = 1.0) {
  std::normal_distribution<double> N(0.0, s);
  return Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); });
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

Sequence lipm_walking(int cycles) {
  constexpr int N = 16;
  constexpr double dt = 0.1, h_over_g = 0.8 / 9.81;
  Eigen::Matrix3d A;
  A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  const Eigen::Vector3d B(dt * dt * dt / 6, dt * dt / 2, dt);
  const Eigen::RowVector3d C(1, 0, -h_over_g);
  const Eigen::RowVector3d Cv(0, 1, 0);
  // Z = Px x0 + Pu U (ZMP), V = Pvx x0 + Pvu U (CoM velocity)
  Eigen::MatrixXd Px(N, 3), Pu = Eigen::MatrixXd::Zero(N, N);
  Eigen::MatrixXd Pvx(N, 3), Pvu = Eigen::MatrixXd::Zero(N, N);
  Eigen::Matrix3d Ak = Eigen::Matrix3d::Identity();
  for (int i = 0; i < N; ++i) {
    Ak = A * Ak;
    Px.row(i) = C * Ak;
    Pvx.row(i) = Cv * Ak;
    Eigen::Matrix3d Aj = Eigen::Matrix3d::Identity();
    for (int j = i; j >= 0; --j) {
      Pu(i, j) = C * Aj * B;
      Pvu(i, j) = Cv * Aj * B;
      Aj = A * Aj;
    }
  }
  // cost: track a walking speed, keep the ZMP near the foot (weakly), penalise jerk
  const double w_jerk = 1e-6, w_zmp = 1e-2, v_ref = 0.25;
  Sequence s;
  s.changed = UpdateVectors;
  Eigen::Vector3d x0(0, 0, 0);
  Solver solver({N, 0, N});
  // footsteps every 8 samples, 0.2 m apart, support interval ±0.05 m around the foot
  auto foot = [](int k) { return 0.2 * (k / 8); };
  for (int t = 0; t < cycles; ++t) {
    Problem p({N, 0, N});
    p.H = Pvu.transpose() * Pvu + w_zmp * Pu.transpose() * Pu +
          w_jerk * Eigen::MatrixXd::Identity(N, N);
    Eigen::VectorXd zref(N);
    for (int i = 0; i < N; ++i) zref[i] = foot(t + i + 1);
    p.g = Pvu.transpose() * (Pvx * x0 - Eigen::VectorXd::Constant(N, v_ref)) +
          w_zmp * Pu.transpose() * (Px * x0 - zref);
    p.A = Pu;
    for (int i = 0; i < N; ++i) {
      p.l[i] = zref[i] - 0.05 - Px.row(i) * x0;
      p.u[i] = zref[i] + 0.05 - Px.row(i) * x0;
    }
    // closed loop: apply the first jerk to advance the state
    solver.solve(p);
    x0 = A * x0 + B * solver.x()[0];
    s.problems.push_back(std::move(p));
  }
  return s;
}

Sequence whole_body(int nv, int points, int cycles) {
  std::mt19937 rng(17);
  const int nf = 3 * points, n = nv + nf;
  const bool full_dynamics = nv + 0 == 36 && points == 8;
  const int n_eq = 36;
  const double mu = 0.7;
  // slowly drifting model: mass matrix, contact Jacobian, task Jacobian
  const Eigen::MatrixXd G = gaussian(nv, nv, rng);
  Eigen::MatrixXd M0 = G * G.transpose() / nv + Eigen::MatrixXd::Identity(nv, nv);
  Eigen::MatrixXd Jc0 = gaussian(nf, nv, rng);
  Eigen::MatrixXd Jt0 = gaussian(24, nv, rng);
  Eigen::MatrixXd Jcontact0 = gaussian(30, nv, rng);
  Eigen::VectorXd h0 = gaussian(nv, 1, rng, 5.0);
  h0.head(6) << 0, 0, 30, 0, 0, 0;  // gravity on the base: contact forces must carry it
  Sequence s;
  s.changed = UpdateAll;
  for (int t = 0; t < cycles; ++t) {
    const double phase = 0.05 * t;
    const Eigen::MatrixXd M = M0 + 0.01 * std::sin(phase) * Eigen::MatrixXd::Identity(nv, nv);
    const Eigen::MatrixXd Jc = Jc0 * (1.0 + 0.01 * std::cos(phase));
    const Eigen::MatrixXd Jt = Jt0 * (1.0 + 0.01 * std::sin(2 * phase));
    Eigen::VectorXd a_des(24);
    for (int i = 0; i < 24; ++i) a_des[i] = 3.0 * std::sin(phase + 0.3 * i);
    Problem p({n, n_eq, 5 * points});
    // cost: tasks ½‖Jt q̈ - a_des‖² + posture 1e-2‖q̈‖² + force regularisation 1e-4‖f‖²
    p.H.setZero();
    p.H.topLeftCorner(nv, nv) = Jt.transpose() * Jt + 1e-2 * Eigen::MatrixXd::Identity(nv, nv);
    p.H.bottomRightCorner(nf, nf).diagonal().setConstant(1e-4);
    p.g.setZero();
    p.g.head(nv) = -Jt.transpose() * a_des;
    if (full_dynamics) {  // M q̈ - Jcᵀ f = -h  (36 rows)
      p.A_eq.leftCols(nv) = M;
      p.A_eq.rightCols(nf) = -Jc.transpose();
      p.b_eq = -h0;
    } else {  // floating-base rows (6) and contact accelerations J q̈ = -J̇q̇ (30)
      p.A_eq.setZero();
      p.A_eq.topLeftCorner(6, nv) = M.topRows(6);
      p.A_eq.topRightCorner(6, nf) = -Jc.leftCols(6).transpose();
      p.A_eq.bottomLeftCorner(30, nv) = Jcontact0;
      p.b_eq.head(6) = -h0.head(6);
      for (int i = 0; i < 30; ++i) p.b_eq[6 + i] = 0.2 * std::cos(phase + i);
    }
    // per point: f_z ≥ 0 and the friction pyramid |f_x|, |f_y| ≤ μ f_z (rows touch 3 columns)
    p.A.setZero();
    for (int c = 0; c < points; ++c) {
      const int f = nv + 3 * c;
      const int r = 5 * c;
      p.A(r, f + 2) = 1.0;
      p.l[r] = 0.0;
      p.A(r + 1, f) = 1, p.A(r + 1, f + 2) = -mu;
      p.A(r + 2, f) = -1, p.A(r + 2, f + 2) = -mu;
      p.A(r + 3, f + 1) = 1, p.A(r + 3, f + 2) = -mu;
      p.A(r + 4, f + 1) = -1, p.A(r + 4, f + 2) = -mu;
      for (int k = 1; k < 5; ++k) p.u[r + k] = 0.0;
    }
    // joint acceleration limits on the actuated joints
    p.lb.head(nv).setConstant(-kInf);
    p.ub.head(nv).setConstant(kInf);
    p.lb.segment(6, nv - 6).setConstant(-20.0);
    p.ub.segment(6, nv - 6).setConstant(20.0);
    s.problems.push_back(std::move(p));
  }
  return s;
}

Sequence multi_contact_preview(int contacts, int cycles) {
  std::mt19937 rng(contacts * 101);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  constexpr int K = 20;       // preview samples
  constexpr double dt = 0.1;  // sample period
  constexpr double g = 9.81;  // wrenches are normalised by m·g
  // feet (contacts 0, 1): μ 0.7, sole 0.2 x 0.1; hands: μ 0.4, palm 0.06 x 0.06
  const int nu = 6 * contacts, n = K * nu, nx = 9;
  // contact frames: positions around the CoM, normals tilted up to 30°
  std::vector<Eigen::Matrix3d> R(contacts);
  std::vector<Eigen::Vector3d> pos(contacts);
  for (int c = 0; c < contacts; ++c) {
    const Eigen::Vector3d axis = Eigen::Vector3d(U(rng), U(rng), 0).normalized();
    R[c] = Eigen::AngleAxisd(0.52 * std::abs(U(rng)), axis).toRotationMatrix() *
           Eigen::AngleAxisd(3.14 * U(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pos[c] = Eigen::Vector3d(0.3 * U(rng) + (c % 2 ? 0.15 : -0.15), 0.3 * U(rng),
                             c < 2 ? 0.0 : 0.6 + 0.3 * U(rng));
  }
  // centroidal dynamics, x = (c, ċ, L/m), linearised about the CoM height 0.8:
  // c̈ = g Σ R f - g e_z,  L̇/m = g Σ ((p - c_ref) × R f + R τ)
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Identity(nx, nx);
  Ad.block(0, 3, 3, 3).diagonal().setConstant(dt);
  Eigen::MatrixXd Bd = Eigen::MatrixXd::Zero(nx, nu);
  const Eigen::Vector3d c_ref(0, 0, 0.8);
  for (int c = 0; c < contacts; ++c) {
    const Eigen::Matrix3d Fw = g * R[c];
    Bd.block(0, 6 * c, 3, 3) = 0.5 * dt * dt * Fw;
    Bd.block(3, 6 * c, 3, 3) = dt * Fw;
    Bd.block(6, 6 * c, 3, 3) = dt * skew(pos[c] - c_ref) * Fw;
    Bd.block(6, 6 * c + 3, 3, 3) = dt * g * R[c];
  }
  Eigen::VectorXd dgrav = Eigen::VectorXd::Zero(nx);  // gravity drift per sample
  dgrav[2] = -0.5 * g * dt * dt;
  dgrav[5] = -g * dt;
  // stacked prediction X = Φ x0 + Ψ U + Γ
  Eigen::MatrixXd Phi(K * nx, nx), Psi = Eigen::MatrixXd::Zero(K * nx, n);
  Eigen::VectorXd Gam(K * nx);
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(nx, nx);
  Eigen::VectorXd gk = Eigen::VectorXd::Zero(nx);
  for (int k = 0; k < K; ++k) {
    Ak = Ad * Ak;
    gk = Ad * gk + dgrav;
    Phi.middleRows(k * nx, nx) = Ak;
    Gam.segment(k * nx, nx) = gk;
    Eigen::MatrixXd Aj = Eigen::MatrixXd::Identity(nx, nx);
    for (int j = k; j >= 0; --j) {
      Psi.block(k * nx, j * nu, nx, nu) = Aj * Bd;
      Aj = Ad * Aj;
    }
  }
  Eigen::VectorXd wx(K * nx);
  for (int k = 0; k < K; ++k) {
    const double terminal = k == K - 1 ? 10.0 : 1.0;
    wx.segment(k * nx, nx) << 100, 100, 100, 1, 1, 1, 10, 10, 10;
    wx.segment(k * nx, nx) *= terminal;
  }
  Eigen::VectorXd wu(n);
  for (int i = 0; i < n; ++i) wu[i] = i % 6 < 3 ? 1e-3 : 1e-2;
  const Eigen::MatrixXd Q =
      Psi.transpose() * wx.asDiagonal() * Psi + Eigen::MatrixXd(wu.asDiagonal());

  // constraint rows per contact and sample, in the local frame (f, τ): 4 friction, 4 CoP
  constexpr int rows_per = 8;
  auto local_rows = [](double mu, double X, double Y) {
    Eigen::MatrixXd local(8, 6);
    local << 1, 0, -mu, 0, 0, 0,  //
        -1, 0, -mu, 0, 0, 0,      //
        0, 1, -mu, 0, 0, 0,       //
        0, -1, -mu, 0, 0, 0,      //
        0, 0, -Y, 1, 0, 0,        // τ_x ≤ Y f_z
        0, 0, -Y, -1, 0, 0,       //
        0, 0, -X, 0, 1, 0,        // τ_y ≤ X f_z
        0, 0, -X, 0, -1, 0;
    return local;
  };
  const Eigen::MatrixXd foot_rows = local_rows(0.7, 0.1, 0.05);
  const Eigen::MatrixXd hand_rows = local_rows(0.4, 0.03, 0.03);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K * contacts * rows_per, n);
  Eigen::MatrixXd Aeq = Eigen::MatrixXd::Zero(K, n);
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < contacts; ++c) {
      const int col = k * nu + 6 * c;
      A.block((k * contacts + c) * rows_per, col, rows_per, 6) = c < 2 ? foot_rows : hand_rows;
      Aeq.block(k, col, 1, 3) = R[c].row(2);  // world-vertical force of this contact
    }

  Sequence s;
  s.changed = UpdateVectors;
  for (int k = 0; k < K; ++k) {
    s.mpc_A.push_back(Ad);
    s.mpc_B.push_back(Bd);
    s.mpc_W.push_back(wx.segment(k * nx, nx).asDiagonal());
    s.mpc_R.push_back(wu.segment(k * nu, nu).asDiagonal());
  }
  for (int t = 0; t < cycles; ++t) {
    // the CoM reference sways and the measured state wanders between replans
    const double phase = 0.1 * t;
    Eigen::VectorXd x0(nx);
    x0 << 0.02 * std::sin(phase), 0.02 * std::cos(phase), 0.8, 0.05 * std::cos(phase), 0, 0, 0, 0,
        0;
    Eigen::VectorXd xref(K * nx);
    for (int k = 0; k < K; ++k) {
      const double tk = phase + 0.1 * (k + 1);
      xref.segment(k * nx, nx) << 0.15 * std::sin(2 * tk), 0.08 * std::sin(tk), 0.8, 0, 0, 0, 0, 0,
          0;
    }
    Problem p({n, K, K * contacts * rows_per});
    p.H = Q;
    p.g = Psi.transpose() * wx.asDiagonal() * (Phi * x0 + Gam - xref);
    p.A = A;
    p.u.setZero();
    p.A_eq = Aeq;
    for (int k = 0; k < K; ++k) p.b_eq[k] = 1.0 + 0.2 * std::sin(phase + 0.3 * k);
    for (int i = 0; i < n; ++i)
      if (i % 6 == 2) p.lb[i] = 0.0;  // unilateral normal force as a bound
    s.problems.push_back(std::move(p));
  }
  return s;
}

}  // namespace corniche::qp::bench
