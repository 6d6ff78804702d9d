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

namespace {

// One whole-body step of `config` with τ eliminated and the same step with eq. (18)'s τ
// variables (the reference formulation, an independently assembled QP): q̈, q̈_o, λ and τ agree.
void expect_formulations_agree(const cm::RobotDescription& robot, cw::ControllerConfig config,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const cw::WholeBodyReference& ref, int* saturated = nullptr) {
  config.eliminate_torques = true;
  cw::WholeBodyController reduced(robot.model, robot, config);
  config.eliminate_torques = false;
  cw::WholeBodyController full(robot.model, robot, config);
  const auto rr = reduced.step(q, v, ref, 5e-3);
  const auto rf = full.step(q, v, ref, 5e-3);
  ASSERT_EQ(rr.status, corniche::qp::Status::Optimal) << rr.message;
  ASSERT_EQ(rf.status, corniche::qp::Status::Optimal) << rf.message;
  // The reduced QP really is smaller: no τ variable, 6 dynamics equalities instead of nv.
  const auto& L = full.qp().layout();
  EXPECT_EQ(reduced.qp().problem().dimensions().n, L.n() - L.n_tau);
  EXPECT_EQ(full.qp().problem().dimensions().n, L.n());
  EXPECT_EQ(full.qp().problem().dimensions().n_eq - reduced.qp().problem().dimensions().n_eq,
            L.n_tau);
  const auto close = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    if (a.size() == 0) return;
    EXPECT_LT((a - b).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + b.lpNorm<Eigen::Infinity>()))
        << what << ": reduced " << a.transpose() << "\nfull " << b.transpose();
  };
  close(reduced.qdd(), full.qdd(), "qdd");
  close(reduced.qdd_object(), full.qdd_object(), "qdd_object");
  close(reduced.qp().x().segment(L.lambda(), L.n_lambda),
        full.qp().x().segment(L.lambda(), L.n_lambda), "lambda");
  close(reduced.tau(), full.tau(), "tau");
  for (int c = 0; c < L.n_contacts; ++c)
    close(reduced.contact_wrench(c), full.contact_wrench(c), "contact wrench");
  if (saturated != nullptr) {
    *saturated = 0;
    for (int j = 0; j < robot.model.nj; ++j)
      *saturated += std::abs(full.tau()(j)) > robot.model.tau_max(j) - 1e-6 ? 1 : 0;
  }
}

}  // namespace

// The reduced QP (τ eliminated, torque limits as rows on (q̈, λ)) against eq. (18) in full on
// several states: standing still; one sole with joint velocities and a swing target; torque
// limits lowered so that some are active; both soles and both palms squeezing a held box
// (reciprocal contacts, object dynamics, force tasks).
TEST_F(Mistral, ReducedAndFullFormulationsAgree) {
  const cm::Model& m = robot->model;
  const Eigen::VectorXd q0 = robot->q_half_sitting;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  const cw::ControllerConfig config;
  {
    SCOPED_TRACE("standing");
    expect_formulations_agree(*robot, config, q0, v, standing_reference(q0));
  }
  Eigen::VectorXd q = q0;
  for (int j = 0; j < m.nj; ++j) q(7 + j) += 0.02 * std::sin(1.0 + j);
  for (int j = 0; j < m.nj; ++j) v(6 + j) = 0.1 * std::cos(2.0 + j);
  {
    SCOPED_TRACE("one sole, swing target, moving joints");
    auto ref = standing_reference(q);
    ref.com += Eigen::Vector3d(0.02, 0.03, -0.01);
    ref.n_contacts = 1;
    ref.n_targets = 1;
    ref.targets[0].frame = robot->contacts[1].frame_id;
    ref.targets[0].position = Eigen::Vector3d(0.05, -0.09, 0.05);
    ref.targets[0].position_weight = 20.0;
    ref.targets[0].orientation_weight = 150.0;
    expect_formulations_agree(*robot, config, q, v, ref);
  }
  {
    SCOPED_TRACE("torque limits active");
    cm::RobotDescription weak = *robot;
    weak.model.tau_max *= 0.05;
    auto ref = standing_reference(q);
    ref.com += Eigen::Vector3d(0.05, 0.0, -0.05);
    int saturated = 0;
    expect_formulations_agree(weak, config, q, v, ref, &saturated);
    EXPECT_GT(saturated, 0) << "no torque limit active: the case tests nothing";
  }
  {
    SCOPED_TRACE("holding a box between the palms");
    cm::Data d(m);
    cm::forwardKinematics(m, d, q);
    cm::updateFramePlacements(m, d);
    auto ref = standing_reference(q);
    const cm::SE3& Xl = d.X_world_frame[static_cast<std::size_t>(robot->contacts[2].frame_id)];
    const cm::SE3& Xr = d.X_world_frame[static_cast<std::size_t>(robot->contacts[3].frame_id)];
    ref.has_object = true;
    ref.object.mass = 2.0;
    ref.object.inertia = Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal();
    ref.object.position = 0.5 * (Xl.p + Xr.p);
    ref.object.velocity = Eigen::Vector3d(0.01, 0.0, 0.02);
    ref.object.angular_velocity = Eigen::Vector3d(0.0, 0.1, 0.05);
    ref.n_contacts = 4;
    for (int c = 2; c < 4; ++c) {
      const cm::SE3& X = c == 2 ? Xl : Xr;
      auto& a = ref.contacts[static_cast<std::size_t>(c)];
      a.surface = c;
      a.friction = 0.7;
      a.on_object = true;
      a.X_object_contact = cm::SE3{X.R, X.p - ref.object.position};  // object axes = world
      a.normal_force_target = 45.0;
      a.normal_force_weight = 1e-3;
    }
    expect_formulations_agree(*robot, config, q, v, ref);
  }
}

// The angular momentum task is about the CoM with the centroidal momentum matrix, in kg m²/s²
// (tasks::MomentumTask's units): standing still with a momentum reference L_ref, the solution's
// L̇, recomputed by Newton–Euler about the CoM from the solved contact wrenches (gravity has no
// moment there), is L̇* = kd (L_ref − L) on x, y; without the task it stays ~0.
TEST_F(Mistral, MomentumTaskSetsTheCentroidalMomentumRateOfTheContactWrenches) {
  const cm::Model& m = robot->model;
  const Eigen::VectorXd q = robot->q_half_sitting;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  auto ref = standing_reference(q);
  ref.angular_momentum << 0.3, -0.2, 0.0;  // kg m²/s; L = 0 at rest
  const auto rate_from_wrenches = [&](cw::ControllerConfig config) {
    cw::WholeBodyController wbc(m, *robot, config);
    const auto r = wbc.step(q, v, ref, 1e-3);
    EXPECT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;
    const Eigen::Vector3d c = wbc.data().com;
    Eigen::Vector3d Ld = Eigen::Vector3d::Zero();
    for (int i = 0; i < 2; ++i) {
      const auto& X = wbc.data().X_world_frame[static_cast<std::size_t>(
          robot->contacts[static_cast<std::size_t>(i)].frame_id)];
      const cw::Vector6d w = wbc.contact_wrench(i);
      Ld += (X.p - c).cross(X.R * w.head<3>()) + X.R * w.tail<3>();
    }
    return Ld;
  };
  // A changing L moves the body, so the posture and base orientation tasks (q̈ = 0 wanted) are
  // off here; the CoM task stays (its c̈ = 0 is compatible: moments come from the CoPs).
  cw::ControllerConfig config;
  config.weights.momentum_xy = 1.0;
  config.weights.posture = config.weights.base_orientation = 0.0;
  const Eigen::Vector3d Ld = rate_from_wrenches(config);
  const double kd = config.gains.momentum_kd;
  EXPECT_NEAR(Ld.x(), kd * 0.3, 1e-3 * kd * 0.3) << Ld.transpose();
  EXPECT_NEAR(Ld.y(), kd * -0.2, 1e-3 * kd * 0.2) << Ld.transpose();
  // Without the task (posture and base orientation back) nothing asks for a rate.
  config = cw::ControllerConfig{};
  config.weights.momentum_xy = 0.0;
  EXPECT_LT(rate_from_wrenches(config).head<2>().norm(), 0.05);
}

// The base orientation task acts on the free-flyer's rotation in its own (local) axes: with the
// stance posture's base turned by θ about a local axis and only this task weighted, the base
// angular acceleration is kp θ axis (v = 0), the feet held by the contacts.
TEST_F(Mistral, BaseOrientationTaskTurnsTheBaseTowardsTheStanceOrientation) {
  const cm::Model& m = robot->model;
  const Eigen::VectorXd q = robot->q_half_sitting;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  auto ref = standing_reference(q);
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const double theta = 0.04;
  const Eigen::Quaterniond qb(q(6), q(3), q(4), q(5));
  const Eigen::Quaterniond qr = qb * Eigen::Quaterniond(Eigen::AngleAxisd(theta, axis));
  ref.posture.segment<4>(3) << qr.x(), qr.y(), qr.z(), qr.w();
  cw::ControllerConfig config;
  config.weights.com_xy = config.weights.com_z = 0.0;
  config.weights.momentum_xy = config.weights.posture = 0.0;
  config.weights.base_orientation = 1e3;
  cw::WholeBodyController wbc(m, *robot, config);
  const auto r = wbc.step(q, v, ref, 1e-3);
  ASSERT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;
  const Eigen::Vector3d expected = config.gains.base_kp * theta * axis;
  EXPECT_LT((wbc.qdd().segment<3>(3) - expected).norm(), 1e-3 * expected.norm())
      << wbc.qdd().segment<3>(3).transpose() << " vs " << expected.transpose();
  // With the task off the base hardly turns (the joint posture is met on every joint, legs
  // included: q is the stance's).
  config.weights.base_orientation = 0.0;
  config.weights.posture = 0.2;
  config.gains.posture_on_contact_limbs = true;
  cw::WholeBodyController off(m, *robot, config);
  ASSERT_EQ(off.step(q, v, ref, 1e-3).status, corniche::qp::Status::Optimal);
  EXPECT_LT(off.qdd().segment<3>(3).norm(), 1e-2 * expected.norm());
}

// TaskGains::posture_on_contact_limbs false: no posture on the limbs that carry a contact or a
// contact target, the unbranched chain from that link to the base or a branching body. The
// expected joints are Mistral's by name (the URDF's legs and arm), not from the tree walk.
TEST_F(Mistral, PostureLeavesTheLimbsOfContactsAndTargetsToTheirTasks) {
  const cm::Model& m = robot->model;
  const Eigen::VectorXd q = robot->q_half_sitting;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  auto ref = standing_reference(q);
  cm::Data d(m);
  cm::forwardKinematics(m, d, q);
  cm::updateFramePlacements(m, d);
  const int palm = robot->contacts[2].frame_id;  // left_hand, l_palm: a reach target
  ASSERT_EQ(robot->contacts[2].name, "left_hand");
  ref.n_targets = 1;
  ref.targets[0].frame = palm;
  ref.targets[0].position = d.X_world_frame[static_cast<std::size_t>(palm)].p;
  ref.targets[0].rotation = d.X_world_frame[static_cast<std::size_t>(palm)].R;
  ref.targets[0].position_weight = 20.0;
  ref.targets[0].orientation_weight = 150.0;
  const std::vector<std::string> free = {
      "l_hip_yaw",     "l_hip_roll",   "l_hip_pitch",      "l_knee",          "l_ankle_pitch",
      "l_ankle_roll",  "r_hip_yaw",    "r_hip_roll",       "r_hip_pitch",     "r_knee",
      "r_ankle_pitch", "r_ankle_roll", "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw",
      "l_elbow",       "l_wrist_yaw",  "l_wrist_pitch"};
  const std::vector<std::string> kept = {"chest_yaw",     "chest_pitch",      "neck_yaw",
                                         "neck_pitch",    "r_shoulder_pitch", "r_elbow",
                                         "r_wrist_pitch", "r_gripper"};
  auto weight_of = [&](const cw::WholeBodyController& wbc, const std::string& joint) {
    for (int j = 0; j < m.nj; ++j)
      if (m.joint_names[static_cast<std::size_t>(j)] == joint)
        return wbc.qp().input().posture_weight(6 + j);
    ADD_FAILURE() << "no joint " << joint;
    return -1.0;
  };
  cw::ControllerConfig config;
  config.weights.posture = 2.0;
  config.gains.posture_on_contact_limbs = false;
  cw::WholeBodyController wbc(m, *robot, config);
  ASSERT_EQ(wbc.step(q, v, ref, 1e-3).status, corniche::qp::Status::Optimal);
  for (const auto& j : free) EXPECT_EQ(weight_of(wbc, j), 0.0) << j;
  for (const auto& j : kept) EXPECT_EQ(weight_of(wbc, j), 2.0) << j;
  // mc_rtc's PostureTask (posture_on_contact_limbs true) keeps the posture on every joint.
  config.gains.posture_on_contact_limbs = true;
  cw::WholeBodyController all(m, *robot, config);
  ASSERT_EQ(all.step(q, v, ref, 1e-3).status, corniche::qp::Status::Optimal);
  for (const auto& j : free) EXPECT_EQ(weight_of(all, j), 2.0) << j;
}
