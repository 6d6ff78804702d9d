// CRBA, RNEA, ABA: identities between independent algorithms and energy.
#include <Eigen/Eigenvalues>

#include "control/model/crba.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/rnea.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

class DynamicsTest : public RobotTest {};
CORNICHE_ROBOTS(DynamicsTest);

TEST_P(DynamicsTest, MassMatrixIsSymmetricPositiveDefinite) {
  const Model& m = model();
  Data data(m);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd& M = crba(m, data, randomQ());
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
  }
}

TEST_P(DynamicsTest, MassMatrixMatchesRneaColumns) {
  const Model& m = model();
  Data data(m), ref(m);
  const Eigen::VectorXd q = randomQ(), zero = Eigen::VectorXd::Zero(m.nv);
  const Eigen::MatrixXd M = crba(m, data, q);
  const Eigen::VectorXd g = generalizedGravity(m, ref, q);
  for (int k = 0; k < m.nv; ++k) {
    const Eigen::VectorXd col = rnea(m, ref, q, zero, unit(k)) - g;
    EXPECT_LT((M.col(k) - col).norm(), 1e-9 * (1.0 + col.norm())) << "column " << k;
  }
}

TEST_P(DynamicsTest, MassMatrixIsSumOfBodyJacobianInertias) {
  // M = sum_i J_i^T I_i J_i with J_i the Local Jacobian of body i's frame: a second route
  // through the Jacobian code instead of the composite inertias.
  const Model& m = model();
  Data data(m), ref(m);
  const Eigen::VectorXd q = randomQ();
  const Eigen::MatrixXd M = crba(m, data, q);
  computeJointJacobians(m, ref, q);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(m.nv, m.nv);
  Matrix6Xd J(6, m.nv);
  for (int i = 0; i < ref.nb; ++i) {
    frameJacobian(m, ref, m.frameId(m.bodies[i].name), ReferenceFrame::Local, J);
    sum += J.transpose() * m.bodies[i].inertia.matrix() * J;
  }
  for (int i = 1; i < ref.nb; ++i)
    sum(m.bodies[i].idx_v, m.bodies[i].idx_v) += m.bodies[i].armature;
  EXPECT_LT((M - sum).norm(), 1e-10 * M.norm());
}

TEST_P(DynamicsTest, KineticEnergyEqualsSumOverBodies) {
  const Model& m = model();
  Data data(m);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV(2.0);
    const Eigen::MatrixXd M = crba(m, data, q);
    forwardKinematics(m, data, q, v);
    double sum = 0.0;
    for (int i = 0; i < data.nb; ++i) sum += m.bodies[i].inertia.kineticEnergy(data.v_body[i]);
    for (int i = 1; i < data.nb; ++i)  // rotor inertia spins with the joint rate
      sum += 0.5 * m.bodies[i].armature * v(m.bodies[i].idx_v) * v(m.bodies[i].idx_v);
    EXPECT_NEAR(0.5 * v.dot(M * v), sum, 1e-10 * sum);
  }
}

TEST_P(DynamicsTest, BiasForcesAreRneaAtZeroAcceleration) {
  const Model& m = model();
  Data data(m), ref(m);
  const Eigen::VectorXd q = randomQ(), v = randomV(), zero = Eigen::VectorXd::Zero(m.nv);
  const Eigen::VectorXd h = nonLinearEffects(m, data, q, v);
  EXPECT_LT((h - rnea(m, ref, q, v, zero)).norm(), 1e-9 * h.norm());
  EXPECT_LT((generalizedGravity(m, data, q) - rnea(m, ref, q, zero, zero)).norm(), 1e-9 * h.norm());
}

TEST_P(DynamicsTest, GravityTorqueOfBaseIsTotalWeight) {
  // With the base frame aligned with the world, the base force row of g(q) is -m g.
  const Model& m = model();
  Data data(m);
  Eigen::VectorXd q = randomQ();
  q.segment<4>(3) << 0, 0, 0, 1;
  const Eigen::VectorXd g = generalizedGravity(m, data, q);
  EXPECT_LT((g.head<3>() + m.total_mass * m.gravity).norm(), 1e-9);
}

TEST_P(DynamicsTest, ExternalForcesEnterThroughJacobianTranspose) {
  const Model& m = model();
  Data data(m), ref(m);
  const Eigen::VectorXd q = randomQ(), v = randomV(), a = randomV();
  std::vector<Force> fext(ref.nb);
  Eigen::VectorXd expected = rnea(m, ref, q, v, a);
  computeJointJacobians(m, ref, q);
  Matrix6Xd J(6, m.nv);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < ref.nb; ++i) {
    fext[i] =
        Force{Eigen::Vector3d(u(rng), u(rng), u(rng)), Eigen::Vector3d(u(rng), u(rng), u(rng))};
    frameJacobian(m, ref, m.frameId(m.bodies[i].name), ReferenceFrame::Local, J);
    expected -= J.transpose() * fext[i].toVector();
  }
  EXPECT_LT((rnea(m, data, q, v, a, fext) - expected).norm(), 1e-9 * expected.norm());
}

TEST_P(DynamicsTest, RneaInvertsForwardDynamics) {
  const Model& m = model();
  Data data(m), ref(m);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV(), tau = randomV(50.0);
    const Eigen::VectorXd a = forwardDynamics(m, data, q, v, tau);
    const Eigen::VectorXd back = rnea(m, ref, q, v, a);
    EXPECT_LT((back - tau).norm(), 1e-8 * (1.0 + tau.norm()));
  }
}

TEST_P(DynamicsTest, ArticulatedBodyAgreesWithCholesky) {
  const Model& m = model();
  Data data(m), ref(m);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV(), tau = randomV(50.0);
    const Eigen::VectorXd a1 = forwardDynamics(m, data, q, v, tau);
    const Eigen::VectorXd a2 = aba(m, ref, q, v, tau);
    EXPECT_LT((a1 - a2).norm(), 1e-8 * (1.0 + a1.norm()));
  }
}

TEST_P(DynamicsTest, FreeFallHasGravityAcceleration) {
  // No torques, no velocity: the base accelerates with g (in base axes), joints stay.
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ(), zero = Eigen::VectorXd::Zero(m.nv);
  forwardKinematics(m, data, q);
  const Eigen::Matrix3d R = data.X_world_body[0].R;
  const Eigen::VectorXd a = aba(m, data, q, zero, zero);
  // The CoM accelerates with g; the base origin does when the base does not rotate.
  EXPECT_LT(a.tail(m.nj).norm(), 1e-9);
  EXPECT_LT(a.segment<3>(3).norm(), 1e-9);
  EXPECT_LT((R * a.head<3>() - m.gravity).norm(), 1e-9);
}

}  // namespace
}  // namespace corniche::model::test
