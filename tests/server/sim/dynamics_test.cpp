// Independent check of control/model's dynamics: Bullet's btMultiBody, built from the same
// URDF, integrates the same joint and base accelerations for random states (no contacts),
// with and without gravity. This is the model issue's "independent implementation" test.
//
// Bullet has no rotor inertia (armature), so both sides load Mistral without it.
// Conventions: Bullet's base velocity is (world angular velocity, world velocity of the base
// centre of mass); the model's is the base twist in the base frame at its origin. The model's
// base acceleration is d/dt of that local twist; it is converted to d/dt of Bullet's pair.
#include <gtest/gtest.h>

#include <random>

#include "control/model/configuration.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/robot_description.hpp"
#include "server/sim/bullet_robot.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

// Bullet's d/dt of (q_dot of the joints, world omega, world COM velocity) for torques tau.
struct BulletAccel {
  Eigen::VectorXd ddq;  // (nj)
  Eigen::Vector3d omega_dot, vcom_dot;
};

BulletAccel bullet_accelerations(BulletRobot& robot, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                                 const Eigen::Vector3d& gravity) {
  const model::Model& m = robot.model();
  btMultiBody& mb = robot.multibody();
  robot.set_state(q, v);
  mb.clearForcesAndTorques();
  mb.addBaseForce(to_bt(Eigen::Vector3d(mb.getBaseMass() * gravity)));
  for (int k = 0; k < mb.getNumLinks(); ++k)
    mb.addLinkForce(k, to_bt(Eigen::Vector3d(mb.getLinkMass(k) * gravity)));
  for (int j = 0; j < m.nj; ++j) mb.addJointTorque(j, tau[j]);
  const Eigen::Vector3d w0 = to_eigen(mb.getBaseOmega()), v0 = to_eigen(mb.getBaseVel());
  Eigen::VectorXd qd0(m.nj);
  for (int j = 0; j < m.nj; ++j) qd0[j] = mb.getJointVel(j);
  // ABA, then Bullet adds dt * acceleration to the velocities: difference them back
  const double dt = 1e-3;
  btAlignedObjectArray<btScalar> r;
  btAlignedObjectArray<btVector3> sv;
  btAlignedObjectArray<btMatrix3x3> sm;
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, r, sv, sm, false, false, false);
  BulletAccel out;
  out.ddq.resize(m.nj);
  for (int j = 0; j < m.nj; ++j) out.ddq[j] = (mb.getJointVel(j) - qd0[j]) / dt;
  out.omega_dot = (to_eigen(mb.getBaseOmega()) - w0) / dt;
  out.vcom_dot = (to_eigen(mb.getBaseVel()) - v0) / dt;
  return out;
}

class SimDynamics : public ::testing::TestWithParam<bool> {};

TEST_P(SimDynamics, BulletAgreesWithModelForwardDynamics) {
  const bool gravity_on = GetParam();
  model::DescriptionOptions opts;
  opts.apply_rotor_inertia = false;
  model::RobotDescription r =
      model::loadRobotDescription(testing::source("assets/robots/mistral.yaml"), opts);
  model::Model& m = r.model;
  if (!gravity_on) m.gravity.setZero();
  ShapeStore shapes;
  BulletRobot robot(m, shapes, {});
  model::Data data(m);
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = model::randomConfiguration(m, rng);
    Eigen::VectorXd v(m.nv), tau = Eigen::VectorXd::Zero(m.nv);
    for (int i = 0; i < m.nv; ++i) v[i] = n(rng);
    for (int j = 0; j < m.nj; ++j) tau[6 + j] = 5.0 * n(rng);
    const Eigen::VectorXd a = model::aba(m, data, q, v, tau);
    const BulletAccel b = bullet_accelerations(robot, q, v, tau.tail(m.nj), m.gravity);
    const double scale = 1.0 + a.cwiseAbs().maxCoeff();
    EXPECT_LT((b.ddq - a.tail(m.nj)).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial;
    // base: the model's local-twist derivative, as d/dt of Bullet's (omega_w, v_com_w)
    const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
    const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
    const Eigen::Vector3d c = robot.X_body_com()[0].translation();
    const Eigen::Vector3d vl = v.head<3>(), wl = v.segment<3>(3);
    const Eigen::Vector3d al = a.head<3>(), dwl = a.segment<3>(3);
    const Eigen::Vector3d omega_dot = R * dwl;
    const Eigen::Vector3d vcom_dot = R * (al + dwl.cross(c)) + R * wl.cross(vl + wl.cross(c));
    EXPECT_LT((b.omega_dot - omega_dot).cwiseAbs().maxCoeff(), 1e-6 * scale) << trial;
    EXPECT_LT((b.vcom_dot - vcom_dot).cwiseAbs().maxCoeff(), 1e-6 * scale) << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Gravity, SimDynamics, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "WithGravity" : "NoGravity"; });

}  // namespace
}  // namespace corniche::sim
