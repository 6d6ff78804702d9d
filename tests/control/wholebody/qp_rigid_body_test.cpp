// The whole-body QP on rigid boxes whose dynamics are known in closed form (no model code):
// a box standing on the ground, then a second box (the "object") resting on it through a
// reciprocal robot–object contact (eqs. 19–21).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "control/wholebody/generators.hpp"
#include "control/wholebody/wholebody_qp.hpp"

namespace cw = corniche::wholebody;

namespace {

constexpr double kG = 9.81;

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

// Twist of a frame (rotation R_b_c, position p_b_c in the body) from the body twist [v; w].
cw::Matrix6d frame_jacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  cw::Matrix6d J = cw::Matrix6d::Zero();
  J.topLeftCorner<3, 3>() = R.transpose();
  J.topRightCorner<3, 3>() = -R.transpose() * skew(p);
  J.bottomRightCorner<3, 3>() = R.transpose();
  return J;
}

Eigen::Matrix2Xd square(double a) {
  Eigen::Matrix2Xd v(2, 4);
  v << a, -a, -a, a, a, a, -a, -a;
  return v;
}

// A "robot" that is a single free box: nv = 6, no actuated joint.
cw::WholeBodySizes sizes() {
  cw::WholeBodySizes s;
  s.nv = 6;
  s.max_contacts = 2;
  s.max_generators = 16;
  s.max_tasks = 2;
  s.max_dampers = 0;
  return s;
}

void fill_box(cw::WholeBodyInput& in, double m) {
  in.M.setZero();
  in.M.diagonal() << m, m, m, 0.1, 0.1, 0.1;
  in.h.setZero();
  in.h(2) = m * kG;  // −m gᵀ in the body frame (identity orientation)
  in.tau_max.resize(0);
  auto& c = in.contacts[0];
  c.J = frame_jacobian(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.1));
  c.Jdot_v.setZero();
  c.twist.setZero();
  c.n_gen = 16;
  cw::contact_generators(square(0.1), 0.8, c.W.leftCols(16));
  in.n_contacts = 1;
}

}  // namespace

// Standing box: the solution satisfies M q̈ + h = Jᵀ W λ to 1e-9, q̈ = 0, and the ground
// carries exactly the weight.
TEST(WholeBodyQpRigidBody, StandingBoxSatisfiesDynamicsAndCarriesItsWeight) {
  cw::WholeBodyQp qp(sizes());
  auto& in = qp.input();
  fill_box(in, 10.0);
  // A task asking for an upward acceleration the contact forbids.
  auto& t = in.tasks[0];
  t.active = true;
  t.rows = 3;
  t.J.setZero();
  t.J.topLeftCorner<3, 3>().setIdentity();
  t.rhs.head<3>() << 0.5, 0.0, 2.0;
  t.weight.head<3>().setConstant(100.0);
  const auto r = qp.solve();
  ASSERT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;
  const Eigen::VectorXd qdd = qp.qdd();
  const cw::Vector6d w = qp.contact_wrench(0);
  const Eigen::VectorXd residual = in.M * qdd + in.h - in.contacts[0].J.transpose() * w;
  EXPECT_LT(residual.norm(), 1e-9);
  EXPECT_LT(qdd.norm(), 1e-8);
  EXPECT_NEAR(w(2), 10.0 * kG, 1e-7);
  EXPECT_TRUE(cw::wrench_in_contact_cone(w, square(0.1), 0.8));
}

// An object (2 kg box) resting on the robot box through a reciprocal contact: the object's
// dynamics hold with the opposite wrench, both accelerations vanish, and the ground carries
// the weight of both.
TEST(WholeBodyQpRigidBody, ObjectContactIsReciprocal) {
  cw::WholeBodyQp qp(sizes());
  auto& in = qp.input();
  fill_box(in, 10.0);
  const double mo = 2.0;
  in.has_object = true;
  in.M_object.setZero();
  in.M_object.diagonal() << mo, mo, mo, 0.02, 0.02, 0.02;
  in.h_object.setZero();
  in.h_object(2) = mo * kG;
  // Contact frame on the robot's top face, z pointing down (from the object into the robot).
  const Eigen::Matrix3d Rc = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  auto& c = in.contacts[1];
  c.J = frame_jacobian(Rc, Eigen::Vector3d(0, 0, 0.1));
  c.Jdot_v.setZero();
  c.twist.setZero();
  c.n_gen = 16;
  cw::contact_generators(square(0.05), 0.8, c.W.leftCols(16));
  c.on_object = true;
  // The object's centre is 0.05 above the contact point.
  c.J_object = frame_jacobian(Rc, Eigen::Vector3d(0, 0, -0.05));
  in.n_contacts = 2;
  const auto r = qp.solve();
  ASSERT_EQ(r.status, corniche::qp::Status::Optimal) << r.message;
  const auto& L = qp.layout();
  EXPECT_EQ(L.n_object, 6);
  const Eigen::VectorXd qdd = qp.qdd(), qddo = qp.qdd_object();
  const cw::Vector6d w0 = qp.contact_wrench(0), w1 = qp.contact_wrench(1);
  const Eigen::VectorXd robot =
      in.M * qdd + in.h - in.contacts[0].J.transpose() * w0 - c.J.transpose() * w1;
  const Eigen::VectorXd object = in.M_object * qddo + in.h_object + c.J_object.transpose() * w1;
  EXPECT_LT(robot.norm(), 1e-9);
  EXPECT_LT(object.norm(), 1e-9);
  EXPECT_LT(qdd.norm(), 1e-7);
  EXPECT_LT(qddo.norm(), 1e-7);
  EXPECT_NEAR(w0(2), 12.0 * kG, 1e-6);
  EXPECT_NEAR(w1(2), 2.0 * kG, 1e-6);  // the object pushes down on the robot with its weight
}
