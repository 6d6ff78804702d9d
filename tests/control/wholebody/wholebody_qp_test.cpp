// The reduced whole-body QP solved with its predicted-idle forces taken out
// (WholeBodyQp::solve_without_fixed_forces) against the same assembled problem solved whole by a
// fresh solver (cold, no elimination), over a sequence of cycles whose contact wrenches swing
// from one side of the supports to the other: generators go idle and come back, so forces
// predicted idle from the previous cycle have to be freed again.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/qp/solver.hpp"
#include "control/wholebody/generators.hpp"
#include "control/wholebody/wholebody_qp.hpp"

namespace cw = corniche::wholebody;
namespace qp = corniche::qp;

namespace {

constexpr double kG = 9.81;
constexpr int kJoints = 12;  // 12 contact rows leave 6 degrees of freedom to the task
constexpr int kNv = 6 + kJoints;

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

// A box body (the floating base) on two square feet at ±0.15 m in y, with kJoints joints whose
// motion also moves the feet a little (a random, fixed coupling in J and M).
struct Rig {
  cw::WholeBodySizes sizes;
  Eigen::MatrixXd M;
  Eigen::MatrixXd J_joint[2];
  Rig() {
    sizes.nv = kNv;
    sizes.max_contacts = 2;
    sizes.max_generators = 16;
    sizes.max_tasks = 2;
    sizes.max_dampers = 0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd R(kNv, kNv);
    for (int i = 0; i < R.size(); ++i) R.data()[i] = u(rng);
    M = 0.05 * R * R.transpose();
    M.diagonal().head(3).array() += 30.0;
    M.diagonal().segment(3, 3).array() += 1.5;
    M.diagonal().tail(kJoints).array() += 0.5;
    for (auto& Jj : J_joint) {
      Jj.resize(6, kJoints);
      for (int i = 0; i < Jj.size(); ++i) Jj.data()[i] = 0.2 * u(rng);
    }
  }

  // Cycle t: the base is asked to roll and sway with amplitude `swing`.
  void fill(cw::WholeBodyInput& in, double t, double swing) const {
    in.M = M;
    in.h.setZero();
    in.h(2) = M(0, 0) * kG;
    for (int j = 0; j < kJoints; ++j) in.h(6 + j) = 2.0 * std::sin(0.3 * t + j);
    in.tau_max.setConstant(60.0);
    Eigen::Matrix2Xd sole(2, 4);
    sole << 0.1, -0.1, -0.1, 0.1, 0.05, 0.05, -0.05, -0.05;
    for (int c = 0; c < 2; ++c) {
      auto& ci = in.contacts[static_cast<std::size_t>(c)];
      const Eigen::Vector3d p(0.0, c == 0 ? 0.15 : -0.15, -0.8);
      ci.J.setZero();
      ci.J.block<3, 3>(0, 0).setIdentity();
      ci.J.block<3, 3>(0, 3) = -skew(p);
      ci.J.block<3, 3>(3, 3).setIdentity();
      ci.J.rightCols(kJoints) = J_joint[c];
      ci.Jdot_v.setZero();
      ci.twist.setZero();
      ci.n_gen = 16;
      cw::contact_generators(sole, 0.7, ci.W.leftCols(16));
    }
    in.n_contacts = 2;
    in.has_object = false;
    // base task: sway in y and roll, which moves the load between the feet and across each
    auto& task = in.tasks[0];
    task.active = true;
    task.rows = 6;
    task.J.setZero();
    task.J.leftCols(6).setIdentity();
    task.rhs.setZero();
    task.rhs(1) = swing * 2.0 * std::sin(0.21 * t);
    task.rhs(3) = swing * 6.0 * std::sin(0.13 * t + 1.0);
    task.rhs(4) = swing * 3.0 * std::cos(0.17 * t);
    task.weight.setConstant(10.0);
    in.tasks[1].active = false;
    in.posture_weight.setConstant(0.2);
    in.posture_rhs.setZero();
    in.posture_weight.head(6).setZero();
    in.eliminate_torques = true;
  }
};

TEST(WholeBodyQp, ForcesTakenOutAsIdleGiveTheWholeProblemsOptimum) {
  const Rig rig;
  cw::WholeBodyQp wq(rig.sizes);
  int fixed_cycles = 0, rerun_cycles = 0;
  double worst = 0.0;
  for (int k = 0; k < 120; ++k) {
    rig.fill(wq.input(), k, 1.0);
    const qp::Result r = wq.solve();
    ASSERT_EQ(r.status, qp::Status::Optimal) << "cycle " << k << ": " << r.message;
    fixed_cycles += wq.fixed_forces() > 0;
    rerun_cycles += wq.elimination_rounds() > 1;

    // reference: the same assembled problem, whole, by a cold solver
    const qp::Problem& p = wq.problem();
    qp::Solver ref(p.dimensions());
    const qp::Result rr = ref.solve(p);
    ASSERT_EQ(rr.status, qp::Status::Optimal) << "cycle " << k;
    const cw::VariableLayout& L = wq.layout();
    // problem's variables [λ, q̈]; WholeBodyQp::x() is eq. (18)'s [q̈, λ, τ]
    Eigen::VectorXd y(p.dimensions().n);
    y.head(L.n_lambda) = wq.x().segment(L.lambda(), L.n_lambda);
    y.tail(L.nv) = wq.qdd();
    const double diff =
        (y - ref.x()).lpNorm<Eigen::Infinity>() / (1.0 + ref.x().lpNorm<Eigen::Infinity>());
    worst = std::max(worst, diff);
    EXPECT_LT(diff, 1e-9) << "cycle " << k;
    // and τ from the reference's solution
    const Eigen::VectorXd tau = p.A.topRows(L.n_tau) * ref.x() + wq.input().h.tail(L.n_tau);
    EXPECT_LT((wq.tau() - tau).lpNorm<Eigen::Infinity>(),
              1e-7 * (1.0 + tau.lpNorm<Eigen::Infinity>()))
        << "cycle " << k;
  }
  // the path under test was taken, and the prediction was wrong on some cycles
  EXPECT_GT(fixed_cycles, 30);
  EXPECT_GT(rerun_cycles, 0);
  std::printf("max relative difference %.2e, cycles with fixed forces %d, re-solved %d\n", worst,
              fixed_cycles, rerun_cycles);
}

// eq. (18) (τ as variables) never eliminates forces and agrees with the reduced QP.
TEST(WholeBodyQp, FullFormulationAgreesWithTheEliminatingReducedOne) {
  const Rig rig;
  cw::WholeBodyQp reduced(rig.sizes), full(rig.sizes);
  for (int k = 0; k < 40; ++k) {
    rig.fill(reduced.input(), 3 * k, 1.0);
    rig.fill(full.input(), 3 * k, 1.0);
    full.input().eliminate_torques = false;
    ASSERT_EQ(reduced.solve().status, qp::Status::Optimal);
    ASSERT_EQ(full.solve().status, qp::Status::Optimal);
    EXPECT_EQ(full.fixed_forces(), 0);
    EXPECT_EQ(full.elimination_rounds(), 1);
    const int n = full.layout().n();
    EXPECT_LT((reduced.x().head(n) - full.x().head(n)).lpNorm<Eigen::Infinity>(),
              1e-8 * (1.0 + full.x().head(n).lpNorm<Eigen::Infinity>()))
        << "cycle " << k;
  }
}

}  // namespace
