// Frame Jacobians and J_dot v against finite differences on the configuration manifold.
#include "control/model/jacobian.hpp"

#include "control/model/configuration.hpp"
#include "control/model/kinematics.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

class JacobianTest : public RobotTest {};
CORNICHE_ROBOTS(JacobianTest);

// Finite-difference twist of frame f between configurations, in reference `ref`.
Vector6d fdTwist(const Model& m, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double h,
                 int f, ReferenceFrame ref) {
  Data d0(m), d1(m);
  forwardKinematics(m, d0, q0);
  forwardKinematics(m, d1, q1);
  const SE3 X0 = framePlacement(m, d0, f), X1 = framePlacement(m, d1, f);
  const Vector6d local = log6(X0.inverse() * X1) / h;  // body twist, first order
  if (ref == ReferenceFrame::Local) return local;
  const Motion ml = Motion::fromVector(local);
  if (ref == ReferenceFrame::World) return X0.act(ml).toVector();
  Vector6d out;
  out << (X1.p - X0.p) / h, X0.R * ml.w;
  return out;
}

TEST_P(JacobianTest, FrameJacobiansMatchFiniteDifferences) {
  const Model& m = model();
  Data data(m);
  const double h = 1e-7;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = randomQ();
    computeJointJacobians(m, data, q);
    for (int f : {m.frameId(desc_->end_effectors.at("left_foot")),
                  m.frameId(desc_->end_effectors.at("right_hand")), m.frameId(m.bodies[0].name),
                  static_cast<int>(m.frames.size()) - 1}) {
      for (ReferenceFrame ref :
           {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
        Matrix6Xd J(6, m.nv);
        frameJacobian(m, data, f, ref, J);
        for (int k = 0; k < m.nv; ++k) {
          // Central differences of the twist: average of the forward and backward steps.
          const Vector6d fd = 0.5 * (fdTwist(m, q, plus(q, unit(k), h), h, f, ref) -
                                     fdTwist(m, q, plus(q, unit(k), -h), h, f, ref));
          EXPECT_LT((J.col(k) - fd).norm(), 1e-6)
              << "frame " << m.frames[f].name << " dof " << k << " ref " << int(ref);
        }
      }
    }
  }
}

TEST_P(JacobianTest, FrameVelocityIsJacobianTimesV) {
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  forwardKinematics(m, data, q, v);
  updateJointJacobians(m, data);
  const int f = m.frameId(desc_->end_effectors.at("left_hand"));
  for (ReferenceFrame ref :
       {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
    Matrix6Xd J(6, m.nv);
    frameJacobian(m, data, f, ref, J);
    EXPECT_LT((J * v - frameVelocity(m, data, f, ref).toVector()).norm(), 1e-10);
  }
}

TEST_P(JacobianTest, AccelerationBiasMatchesTimeDerivativeOfJv) {
  const Model& m = model();
  Data data(m), d(m);
  const double h = 1e-6;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV();
    forwardKinematics(m, data, q, v);
    for (int f :
         {m.frameId(desc_->end_effectors.at("right_foot")),
          m.frameId(desc_->end_effectors.at("left_gripper")), m.frameId(m.bodies[0].name)}) {
      for (ReferenceFrame ref :
           {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
        Matrix6Xd Jp(6, m.nv), Jm(6, m.nv);
        computeJointJacobians(m, d, plus(q, v, h));
        frameJacobian(m, d, f, ref, Jp);
        computeJointJacobians(m, d, plus(q, v, -h));
        frameJacobian(m, d, f, ref, Jm);
        const Vector6d fd = (Jp - Jm) * v / (2 * h);
        const Vector6d bias = frameAccelerationBias(m, data, f, ref);
        EXPECT_LT((bias - fd).norm(), 1e-6 * (1.0 + fd.norm()))
            << "frame " << m.frames[f].name << " ref " << int(ref);
      }
    }
  }
}

TEST_P(JacobianTest, ClassicalAccelerationIsSecondDerivativeOfPosition) {
  const Model& m = model();
  Data data(m), d(m);
  const double h = 1e-4;
  const Eigen::VectorXd q = randomQ(), v = randomV();
  forwardKinematics(m, data, q, v);
  const int f = m.frameId(desc_->end_effectors.at("left_hand"));
  auto pos = [&](double t) {
    forwardKinematics(m, d, plus(q, v, t));
    return framePlacement(m, d, f).p;
  };
  const Eigen::Vector3d fd = (pos(h) - 2 * pos(0) + pos(-h)) / (h * h);
  const Vector6d a = frameClassicalAccelerationBias(m, data, f, ReferenceFrame::LocalWorldAligned);
  EXPECT_LT((a.head<3>() - fd).norm(), 1e-4 * (1.0 + fd.norm()));
}

TEST_P(JacobianTest, FrameAccelerationIsJaPlusBias) {
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ(), v = randomV(), a = randomV();
  forwardKinematics(m, data, q, v, a);
  updateJointJacobians(m, data);
  const int f = m.frameId(desc_->end_effectors.at("right_hand"));
  for (ReferenceFrame ref :
       {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
    Matrix6Xd J(6, m.nv);
    frameJacobian(m, data, f, ref, J);
    const Vector6d expected = J * a + frameAccelerationBias(m, data, f, ref);
    EXPECT_LT((frameAcceleration(m, data, f, ref).toVector() - expected).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace corniche::model::test
