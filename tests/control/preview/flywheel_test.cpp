// The per-sample flywheel model (eqs. 12–14) against an RK4 integration of the 3-D
// Newton–Euler equations (1)–(2), and the condensed cost (eqs. 8, 15) against an explicit Ψ.
#include "control/preview/flywheel.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "control/preview/condense.hpp"

namespace corniche::preview {
namespace {

ContactModel random_contact(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  ContactModel c;
  c.rotation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  c.position = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return c;
}

TEST(Flywheel, OneSampleMatchesNewtonEulerIntegration) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const ContactModel c[2] = {random_contact(rng), random_contact(rng)};
    Vector6d w[2];
    for (auto& x : w) x = 100 * Vector6d::Random();
    const double m = 40 + 20 * std::abs(u(rng)), T = 0.05 + 0.2 * std::abs(u(rng));
    const Eigen::Vector3d g(0, 0, -9.81), fe = 20 * Eigen::Vector3d::Random(),
                                          pe = Eigen::Vector3d::Random(),
                                          le = 5 * Eigen::Vector3d::Random();
    Eigen::Vector3d r = Eigen::Vector3d::Random(), v = Eigen::Vector3d::Random(),
                    L = Eigen::Vector3d::Random();
    // World totals of the contact wrenches.
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (int i = 0; i < 2; ++i) F += c[i].rotation * w[i].head<3>();
    SampleKnowns kn;
    kn.duration = T;
    kn.mass = m;
    kn.gravity = R * g;
    kn.ext_force = R * fe;
    kn.ext_moment = (R * pe).cross(R * fe) + R * le;
    kn.r3 = (R * r).z();
    kn.v3 = (R * v).z();
    kn.a3 = (R * (F + fe)).z() / m + kn.gravity.z();  // consistent with eq. (3)
    Matrix6d A;
    Vector6d C;
    flywheel_state_matrices(kn, A, C);
    Eigen::Matrix<double, 6, 12> B;
    for (int i = 0; i < 2; ++i) flywheel_contact_block(kn, c[i], R, B.middleCols<6>(6 * i));
    const Eigen::Vector3d rw = R * r, vw = R * v, Lw = R * L;
    Vector6d x;
    x << m * rw.x(), m * vw.x(), m * rw.y(), m * vw.y(), Lw.x(), Lw.y();
    Eigen::Matrix<double, 12, 1> U;
    U << w[0], w[1];
    const Vector6d predicted = A * x + B * U + C;

    // RK4 on (1)–(2) in the world frame.
    auto deriv = [&](const Eigen::Vector3d& rr, Eigen::Vector3d& dv, Eigen::Vector3d& dL) {
      dv = (F + fe) / m + g;
      dL = (pe - rr).cross(fe) + le;
      for (int i = 0; i < 2; ++i)
        dL += (c[i].position - rr).cross(c[i].rotation * w[i].head<3>()) +
              c[i].rotation * w[i].tail<3>();
    };
    const int n = 400;
    const double h = T / n;
    for (int s = 0; s < n; ++s) {
      Eigen::Vector3d a1, a2, a3, a4, l1, l2, l3, l4;
      deriv(r, a1, l1);
      deriv(r + h / 2 * v, a2, l2);
      deriv(r + h / 2 * v + h * h / 4 * a1, a3, l3);
      deriv(r + h * v + h * h / 2 * a2, a4, l4);
      r += h * v + h * h / 6 * (a1 + a2 + a3);
      v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      L += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    }
    const Eigen::Vector3d r1 = R * r, v1 = R * v, L1 = R * L;
    Vector6d expected;
    expected << m * r1.x(), m * v1.x(), m * r1.y(), m * v1.y(), L1.x(), L1.y();
    EXPECT_LT((predicted - expected).cwiseAbs().maxCoeff(), 1e-8 * (1 + expected.norm()))
        << "trial " << trial << "\n"
        << predicted.transpose() << "\n"
        << expected.transpose();
  }
}

TEST(Condense, MatchesExplicitPredictionMatrices) {
  const int K = 5, nu = 12;
  std::mt19937 rng(3);
  std::vector<Matrix6d> A(K);
  std::vector<Eigen::MatrixXd> B(K);
  std::vector<Vector6d> C(K), free(K + 1), ref(K + 1);
  for (int k = 0; k < K; ++k) {
    A[k] = Matrix6d::Identity() + 0.1 * Matrix6d::Random();
    B[k] = Eigen::MatrixXd::Random(6, nu);
    C[k] = Vector6d::Random();
    ref[k + 1] = Vector6d::Random();
  }
  free[0] = Vector6d::Random();
  for (int k = 0; k < K; ++k) free[k + 1] = A[k] * free[k] + C[k];
  Vector6d wx;
  wx << 1, 10, 1, 10, 100, 100;
  const Eigen::VectorXd wu = Eigen::VectorXd::Constant(nu, 1e-3);
  // Ψ column by column: response of X to a unit input (eq. 7).
  Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(6 * K, K * nu);
  for (int col = 0; col < K * nu; ++col) {
    Vector6d x = Vector6d::Zero();
    for (int k = 0; k < K; ++k) {
      x = A[k] * x;
      if (col / nu == k) x += B[k].col(col % nu);
      Psi.block<6, 1>(6 * k, col) = x;
    }
  }
  Eigen::VectorXd Wdiag(6 * K), e(6 * K);
  for (int k = 0; k < K; ++k)
    Wdiag.segment<6>(6 * k) = wx, e.segment<6>(6 * k) = free[k + 1] - ref[k + 1];
  const Eigen::MatrixXd Q = Psi.transpose() * Wdiag.asDiagonal() * Psi +
                            Eigen::VectorXd(wu.replicate(K, 1)).asDiagonal().toDenseMatrix();
  const Eigen::VectorXd v = Psi.transpose() * Wdiag.asDiagonal() * e;
  Condensed ws(K, nu);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(K * nu, K * nu);
  Eigen::VectorXd g(K * nu);
  condense(A, B, free, ref, wx, wu, ws, H, g);
  const Eigen::MatrixXd H_full = H.selfadjointView<Eigen::Lower>();
  EXPECT_LT((H_full - Q).cwiseAbs().maxCoeff(), 1e-9 * Q.cwiseAbs().maxCoeff());
  EXPECT_LT((g - v).cwiseAbs().maxCoeff(), 1e-9 * v.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace corniche::preview
