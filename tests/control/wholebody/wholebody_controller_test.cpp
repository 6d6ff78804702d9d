// The whole-body QP on Mistral standing in half-sitting on both soles, checked against the
// model's independent algorithms (RNEA for the dynamics, ABA for the forward dynamics, frame
// accelerations for the non-sliding contacts).
#include "control/wholebody/wholebody_controller.hpp"

#include <gtest/gtest.h>

#include "control/model/center_of_mass.hpp"
#include "control/model/configuration.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/rnea.hpp"
#include "control/wholebody/generators.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;

namespace {

struct Mistral : ::testing::Test {
  static void SetUpTestSuite() {
    robot = new cm::RobotDescription(
        cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml"));
  }
  static void TearDownTestSuite() { delete robot; }
  static cm::RobotDescription* robot;

  cw::WholeBodyReference standing_reference(const Eigen::VectorXd& q) const {
    cm::Data d(robot->model);
    cw::WholeBodyReference ref;
    ref.com = cm::centerOfMass(robot->model, d, q);
    ref.posture = q;
    ref.n_contacts = 2;
    ref.contacts[0].surface = 0;  // left_foot
    ref.contacts[1].surface = 1;  // right_foot
    ref.contacts[0].friction = ref.contacts[1].friction = 0.8;
    return ref;
  }
};
cm::RobotDescription* Mistral::robot = nullptr;

}  // namespace

// M q̈ + h = Sᵀτ + Σ Jᵀ W λ holds to 1e-9 when recomputed by RNEA (a second algorithm), the
// contacts do not accelerate, and the CoM stays still.
TEST_F(Mistral, StandingSolutionSatisfiesDynamicsByRnea) {
  const cm::Model& m = robot->model;
  cw::WholeBodyController wbc(m, *robot, cw::ControllerConfig{});
  const Eigen::VectorXd q = robot->q_half_sitting;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  const auto ref = standing_reference(q);
  const auto r = wbc.step(q, v, ref, 1e-3);
  ASSERT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;

  const Eigen::VectorXd qdd = wbc.qdd();
  cm::Data d(m);
  Eigen::VectorXd gen = Eigen::VectorXd::Zero(m.nv);
  gen.tail(m.nj) = wbc.tau();
  cm::computeJointJacobians(m, d, q);
  cm::Matrix6Xd J(6, m.nv);
  double fz = 0.0;
  for (int c = 0; c < 2; ++c) {
    const auto& s = robot->contacts[static_cast<std::size_t>(c)];
    cm::frameJacobian(m, d, s.frame_id, cm::ReferenceFrame::Local, J);
    const cw::Vector6d w = wbc.contact_wrench(c);
    gen += J.transpose() * w;
    fz += w(2);
  }
  const Eigen::VectorXd tau_rnea = cm::rnea(m, d, q, v, qdd);
  EXPECT_LT((tau_rnea - gen).lpNorm<Eigen::Infinity>(),
            1e-9 * (1.0 + gen.lpNorm<Eigen::Infinity>()));
  EXPECT_NEAR(fz, m.total_mass * 9.81, 1e-2);  // regularisation leaves ~1e-4 N

  // Non-sliding: the sole frames do not accelerate (spatial acceleration, Local).
  cm::forwardKinematics(m, d, q, v, qdd);
  for (int c = 0; c < 2; ++c) {
    const auto a = cm::frameAcceleration(
        m, d, robot->contacts[static_cast<std::size_t>(c)].frame_id, cm::ReferenceFrame::Local);
    EXPECT_LT(a.toVector().norm(), 1e-8);
  }
  // CoM still: J_com q̈ + J̇_com v = 0 (v = 0 here).
  cm::jacobianCenterOfMass(m, d, q);
  EXPECT_LT((d.Jcom * qdd).norm(), 1e-4);
}

// ABA (forward dynamics) fed with the QP torques and contact forces reproduces the QP's q̈,
// at a state with non-zero velocity.
TEST_F(Mistral, ForwardDynamicsOfQpForcesReproducesAcceleration) {
  const cm::Model& m = robot->model;
  cw::WholeBodyController wbc(m, *robot, cw::ControllerConfig{});
  const Eigen::VectorXd q = robot->q_half_sitting;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  v.tail(m.nj).setConstant(0.05);
  // Base twist such that the left sole is still: the QP then has consistent contacts.
  auto ref = standing_reference(q);
  ref.com += Eigen::Vector3d(0.01, -0.005, 0.0);  // ask the CoM to move
  ref.n_contacts = 1;
  const auto r = wbc.step(q, v, ref, 1e-3);
  ASSERT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;
  const Eigen::VectorXd qdd = wbc.qdd();
  cm::Data d(m);
  cm::computeJointJacobians(m, d, q);
  cm::Matrix6Xd J(6, m.nv);
  cm::frameJacobian(m, d, robot->contacts[0].frame_id, cm::ReferenceFrame::Local, J);
  Eigen::VectorXd gen = J.transpose() * wbc.contact_wrench(0);
  gen.tail(m.nj) += wbc.tau();
  const Eigen::VectorXd a = cm::aba(m, d, q, v, gen);
  EXPECT_LT((a - qdd).lpNorm<Eigen::Infinity>(), 1e-7 * (1.0 + qdd.lpNorm<Eigen::Infinity>()));
  // Every generator coefficient non-negative and torques within limits.
  const auto& L = wbc.qp().layout();
  EXPECT_GE(wbc.qp().x().segment(L.lambda(), L.n_lambda).minCoeff(), -1e-9);
  EXPECT_TRUE((wbc.tau().cwiseAbs().array() <= m.tau_max.array() + 1e-9).all());
}

// Regression for the flat_long failure at 3.65 s ("bound 80 (lower side) cannot be satisfied"):
// a joint inside its damper interval (or its safety margin) moving towards its limit faster
// than the damper allows used to get q̈ ≥ (v_damper − v)/dt, hundreds of rad/s² in one cycle,
// which the torque limits cannot give. Now the damper gain adapts at entry (mc_rtc's way), the
// QP solves every cycle, and the worst case the bounds allow (q̈ at its lower bound every
// cycle, integrated as the controller does) brakes the joint before its safety margin with
// the analytic deceleration ξ·v/(interval − safety) at most.
TEST_F(Mistral, JointDampersStayFeasibleAndBrakeBeforeTheLimit) {
  const cm::Model& m = robot->model;
  const double dt = 1e-3;
  const cw::ControllerConfig config;
  const auto& ds = config.dampers;
  for (const double start : {0.06, 0.015, 0.005}) {  // in the interval, near, inside safety
    cw::WholeBodyController wbc(m, *robot, config);
    Eigen::VectorXd q = robot->q_half_sitting;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
    const auto ref = standing_reference(q);
    const int j = 3;  // a knee: large inertia below it
    q(7 + j) = m.q_lower(j) + start;
    v(6 + j) = -2.0;  // towards the lower limit, faster than ξ·room/span allows
    double min_dist = 1e9, max_decel = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const auto r = wbc.step(q, v, ref, dt);
      ASSERT_EQ(r.status, corniche::qp::Status::Optimal)
          << "start " << start << " cycle " << k << ": " << r.message;
      const double lo = wbc.qp().input().qdd_lo(6 + j), hi = wbc.qp().input().qdd_hi(6 + j);
      ASSERT_GE(hi, 0.0);  // moving away from the limit is always allowed
      // The QP's own q̈ is inside its bounds.
      EXPECT_GE(wbc.qdd()(6 + j), lo - 1e-6);
      max_decel = std::max(max_decel, lo);
      v(6 + j) += dt * lo;  // worst case towards the limit
      q(7 + j) += dt * v(6 + j);
      min_dist = std::min(min_dist, q(7 + j) - m.q_lower(j));
    }
    if (start > ds.joint_safety) {
      // Braked before the safety margin; the deceleration is the analytic v²/room at entry.
      const double room = start - ds.joint_safety;
      EXPECT_GT(min_dist, ds.joint_safety * 0.5) << "start " << start;
      // Continuous damper: v = ξ·room/span brakes by ξ·v/span, with ξ raised at entry so that
      // the entry speed (or the nominal bound, if larger, reached in the first cycle) fits.
      const double span = ds.joint_interval - ds.joint_safety;
      const double vb = std::max(2.0, ds.joint_damping * room / span);
      const double xi = std::max(ds.joint_damping, vb * span / room);
      EXPECT_LT(max_decel, 1.05 * xi * vb / span) << "start " << start;
    } else {
      // Inside the safety margin: never pushed back in one cycle (q̈ ≥ 0 is all it may ask).
      EXPECT_LE(max_decel, 1e-9);
      continue;
    }
    EXPECT_NEAR(v(6 + j), 0.0, 0.05) << "start " << start;
  }
}

// The centroidal momentum the momentum task uses (data().hg = A_G v, data().dAg_v = Ȧ_G v,
// world axes at the CoM, from computeAllTerms) against central finite differences of the
// momentum computed by a second path (Σ over bodies of their spatial momenta, moved to the CoM)
// along q(t) = q ⊕ (t v + t²/2 a), v(t) = v + t a: ḣ = A_G a + Ȧ_G v.
TEST_F(Mistral, CentroidalMomentumAndItsRateMatchFiniteDifferences) {
  const cm::Model& m = robot->model;
  cw::WholeBodyController wbc(m, *robot, cw::ControllerConfig{});
  Eigen::VectorXd q = robot->q_half_sitting;
  q.head<3>() << 0.1, -0.2, 0.8;
  Eigen::Vector4d quat(0.1, -0.2, 0.3, 0.9);  // x y z w: a tilted, turned base
  quat.normalize();
  q.segment<4>(3) = quat;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(m.nv, -0.6, 0.7);
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(m.nv, 0.9, -1.1);
  // Second path: momentum from the composite of link inertias, h = Σ X_iᵀ I_i v_i at the CoM.
  auto momentum = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    cm::Data d(m);
    cm::forwardKinematics(m, d, qq, vv);
    const Eigen::Vector3d c = cm::centerOfMass(m, d, qq);
    Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < static_cast<int>(m.bodies.size()); ++i) {
      const auto& X = d.X_world_body[static_cast<std::size_t>(i)];
      const auto& I = m.bodies[static_cast<std::size_t>(i)].inertia;
      const auto& vb = d.v_body[static_cast<std::size_t>(i)];  // body twist in body axes
      const Eigen::Vector3d com_i = X.p + X.R * I.com();
      const Eigen::Vector3d w = X.R * vb.w;
      const Eigen::Vector3d vc = X.R * (vb.v + vb.w.cross(I.com()));
      const Eigen::Matrix3d Ic = X.R * I.inertiaAboutCom() * X.R.transpose();
      h.head<3>() += I.m * vc;
      h.tail<3>() += Ic * w + (com_i - c).cross(I.m * vc);
    }
    return h;
  };
  wbc.update_model(q, v);
  const Eigen::Matrix<double, 6, 1> h0 = momentum(q, v);
  EXPECT_LT((wbc.data().hg - h0).norm(), 1e-9 * (1.0 + h0.norm()));
  const double eps = 1e-6;
  auto at = [&](double t) {
    Eigen::VectorXd qt(m.nq);
    cm::integrate(m, q, t * v + 0.5 * t * t * a, 1.0, qt);
    return momentum(qt, v + t * a);
  };
  const Eigen::Matrix<double, 6, 1> hdot_fd = (at(eps) - at(-eps)) / (2 * eps);
  const Eigen::Matrix<double, 6, 1> hdot = wbc.data().Ag * a + wbc.data().dAg_v;
  EXPECT_LT((hdot - hdot_fd).norm(), 1e-5 * (1.0 + hdot.norm())) << hdot.transpose() << "\n"
                                                                 << hdot_fd.transpose();
}
