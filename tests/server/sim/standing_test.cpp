// The robot standing in half-sitting under PD: it holds still, the measured contact forces
// carry its weight and the centre of pressure lies inside the support polygon.
//
// The independent reference is the model's statics: g(q) = S^T tau + J_c^T F with the feet
// wrenches F of minimum norm; tau is fed forward so the PD loop only has to hold the posture.
#include <gtest/gtest.h>

#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

using testing::flat_floor;
using testing::mistral;

// Joint torques (nj) that hold q statically on both feet, by the model's own statics.
Eigen::VectorXd static_torques(const model::RobotDescription& r, const Eigen::VectorXd& q) {
  const model::Model& m = r.model;
  model::Data data(m);
  const Eigen::VectorXd g = model::generalizedGravity(m, data, q);
  model::computeJointJacobians(m, data, q);
  Eigen::MatrixXd Jc(12, m.nv);
  int row = 0;
  for (const char* role : {"left_foot", "right_foot"}) {
    model::Matrix6Xd J(6, m.nv);
    model::frameJacobian(m, data, r.endEffectorFrame(role), model::ReferenceFrame::Local, J);
    Jc.middleRows(row, 6) = J;
    row += 6;
  }
  // base rows: g_base = Jc_base^T F, minimum-norm F
  const Eigen::MatrixXd A = Jc.leftCols(6).transpose();  // 6 x 12
  const Eigen::VectorXd F = A.transpose() * (A * A.transpose()).ldlt().solve(g.head(6));
  return g.tail(m.nj) - Jc.rightCols(m.nj).transpose() * F;
}

TEST(SimStanding, HalfSittingHoldsStillForTenSeconds) {
  World w(mistral(), flat_floor());
  const Eigen::VectorXd q0 = w.initial_q();
  const int nj = mistral().model.nj;
  w.set_feedforward(static_torques(mistral(), q0));
  double worst_joint = 0.0, worst_base = 0.0;
  for (int k = 0; k < 10000; ++k) {
    w.step();
    const Eigen::VectorXd& q = w.q();
    worst_base = std::max(worst_base, (q.head<3>() - q0.head<3>()).norm());
    worst_joint = std::max(worst_joint, (q.tail(nj) - q0.tail(nj)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_base, 1e-3);
  EXPECT_LT(worst_joint, 1e-3);
  EXPECT_NEAR(w.time(), 10.0, 1e-9);
}

TEST(SimStanding, PlainPdSagsUnderGravityButStaysUp) {
  World w(mistral(), flat_floor());
  const Eigen::VectorXd q0 = w.initial_q();
  const int nj = mistral().model.nj;
  for (int k = 0; k < 3000; ++k) w.step();
  EXPECT_NEAR(w.q()[2], q0[2], 5e-3);
  EXPECT_LT((w.q().tail(nj) - q0.tail(nj)).cwiseAbs().maxCoeff(), 0.03);
  // the sag is what the PD law needs to produce the static torques: kp e ~ tau_static
  const Eigen::VectorXd tau = static_torques(mistral(), w.q());
  const int knee = mistral().model.jointId("l_knee");
  const double kp = mistral().gains[knee].kp;
  EXPECT_NEAR(kp * (q0[7 + knee] - w.q()[7 + knee]), tau[knee], 0.15 * std::abs(tau[knee]) + 1.0);
}

TEST(SimStanding, ContactForcesCarryTheWeightWithCopInsideTheFeet) {
  World w(mistral(), flat_floor());
  w.set_feedforward(static_torques(mistral(), w.initial_q()));
  for (int k = 0; k < 2000; ++k) w.step();
  const double mg = w.robot_mass() * 9.81;
  EXPECT_NEAR(w.robot_mass(), mistral().model.total_mass, 1e-9);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_cop = Eigen::Vector3d::Zero();  // sum of fz * cop (world)
  for (const SurfaceContact& c : w.contacts()) {
    const model::ContactSurface* s = mistral().contact(c.name);
    const bool foot = c.name == "left_foot" || c.name == "right_foot";
    EXPECT_EQ(c.in_contact, foot) << c.name;
    if (!foot) continue;
    EXPECT_EQ(c.touching, "floor");
    // sole frame z is world z when standing flat: the wrench's force is the world force
    total += c.wrench.head<3>();
    // centre of pressure inside the sole rectangle (vertices are +-x, +-y)
    const double hx = s->vertices[0].x(), hy = s->vertices[0].y();
    EXPECT_LT(std::abs(c.cop.x()), std::abs(hx)) << c.name;
    EXPECT_LT(std::abs(c.cop.y()), std::abs(hy)) << c.name;
    const int body = mistral().model.frames[c.frame].body;
    const Eigen::Isometry3d X = w.body_poses()[body] * [&] {
      const auto& f = mistral().model.frames[c.frame];
      Eigen::Isometry3d Y = Eigen::Isometry3d::Identity();
      Y.linear() = f.X_body_frame.R;
      Y.translation() = f.X_body_frame.p;
      return Y;
    }();
    moment_cop += c.wrench[2] * (X * c.cop);
  }
  EXPECT_NEAR(total.z(), mg, 0.01 * mg);
  EXPECT_LT(total.head<2>().norm(), 0.01 * mg);
  // the overall CoP lies between the feet, near the CoM's ground projection
  const Eigen::Vector3d cop = moment_cop / total.z();
  EXPECT_LT(std::abs(cop.y()), 0.09);
  EXPECT_LT(std::abs(cop.x() - 0.02), 0.12);
}

TEST(SimStanding, SelfCollisionOnStillStands) {
  // non-adjacent links collide with each other; half-sitting has no such overlap
  WorldOptions o;
  o.self_collision = true;
  World w(mistral(), flat_floor(), o);
  w.set_feedforward(static_torques(mistral(), w.initial_q()));
  for (int k = 0; k < 1000; ++k) w.step();
  EXPECT_LT((w.q().head<3>() - w.initial_q().head<3>()).norm(), 1e-3);
}

}  // namespace
}  // namespace corniche::sim
