// CoM, its Jacobian and bias; centroidal momentum matrix and its bias.
#include "control/model/centroidal.hpp"
#include "control/model/all_terms.hpp"
#include "control/model/center_of_mass.hpp"
#include "control/model/crba.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/rnea.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

class CentroidalTest : public RobotTest {};
CORNICHE_ROBOTS(CentroidalTest);

TEST_P(CentroidalTest, CenterOfMassIsMassWeightedAverage) {
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ();
  centerOfMass(m, data, q);
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int i = 0; i < data.nb; ++i)
    s += m.bodies[i].inertia.m * data.X_world_body[i].act(m.bodies[i].inertia.com());
  EXPECT_NEAR(data.mass, m.total_mass, 1e-12);
  EXPECT_LT((data.com - s / m.total_mass).norm(), 1e-12);
}

TEST_P(CentroidalTest, ComJacobianMatchesFiniteDifferences) {
  const Model& m = model();
  Data data(m), d(m);
  const Eigen::VectorXd q = randomQ();
  const Matrix3Xd J = jacobianCenterOfMass(m, data, q);
  const double h = 1e-7;
  for (int k = 0; k < m.nv; ++k) {
    const Eigen::Vector3d cp = centerOfMass(m, d, plus(q, unit(k), h));
    const Eigen::Vector3d cm = centerOfMass(m, d, plus(q, unit(k), -h));
    EXPECT_LT((J.col(k) - (cp - cm) / (2 * h)).norm(), 1e-7) << "dof " << k;
  }
}

TEST_P(CentroidalTest, ComAccelerationBiasMatchesFiniteDifferences) {
  const Model& m = model();
  Data data(m), d(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  centerOfMass(m, data, q, v);
  const double h = 1e-6;
  // Copies: both calls return a reference to the same d.Jcom.
  const Matrix3Xd Jp = jacobianCenterOfMass(m, d, plus(q, v, h));
  const Matrix3Xd Jm = jacobianCenterOfMass(m, d, plus(q, v, -h));
  const Eigen::Vector3d fd = (Jp - Jm) * v / (2 * h);
  EXPECT_LT((data.com_acc_bias - fd).norm(), 1e-6 * (1.0 + fd.norm()));
  EXPECT_LT((data.com_vel - jacobianCenterOfMass(m, d, q) * v).norm(), 1e-10);
}

TEST_P(CentroidalTest, ComJacobianIsLinearRowsOfAgOverMass) {
  const Model& m = model();
  Data data(m), d(m);
  const Eigen::VectorXd q = randomQ();
  const Matrix6Xd Ag = computeCentroidalMap(m, data, q);
  const Matrix3Xd J = jacobianCenterOfMass(m, d, q);
  EXPECT_LT((Ag.topRows<3>() / m.total_mass - J).norm(), 1e-10);
}

TEST_P(CentroidalTest, MomentumEqualsSumOverBodies) {
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  computeCentroidalMomentumTimeVariation(m, data, q, v);
  Force h = Force::Zero();
  for (int i = 0; i < data.nb; ++i)
    h += data.X_world_body[i].act(m.bodies[i].inertia * data.v_body[i]);
  const Vector6d expected = h.shiftedTo(data.com).toVector();
  EXPECT_LT((data.hg - expected).norm(), 1e-10 * (1.0 + expected.norm()));
}

TEST_P(CentroidalTest, AgIsSumOfBodyMomentumMaps) {
  // A_G = sum_i X*_{G,i} I_i J_i (Local body Jacobians, momenta moved to the CoM).
  const Model& m = model();
  Data data(m), ref(m);
  const Eigen::VectorXd q = randomQ();
  const Matrix6Xd Ag = computeCentroidalMap(m, data, q);
  computeJointJacobians(m, ref, q);
  Matrix6Xd sum = Matrix6Xd::Zero(6, m.nv), J(6, m.nv);
  SE3 X_G_world;
  X_G_world.p = -data.com;
  for (int i = 0; i < ref.nb; ++i) {
    frameJacobian(m, ref, m.frameId(m.bodies[i].name), ReferenceFrame::Local, J);
    sum += (X_G_world * ref.X_world_body[i]).forceMatrix() * m.bodies[i].inertia.matrix() * J;
  }
  EXPECT_LT((Ag - sum).norm(), 1e-10 * Ag.norm());
}

TEST_P(CentroidalTest, AgBiasMatchesFiniteDifferences) {
  const Model& m = model();
  Data data(m), d(m);
  const double h = 1e-6;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV();
    const Vector6d bias = computeCentroidalMomentumTimeVariation(m, data, q, v);
    const Vector6d fd = (Matrix6Xd(computeCentroidalMap(m, d, plus(q, v, h))) * v -
                         Matrix6Xd(computeCentroidalMap(m, d, plus(q, v, -h))) * v) /
                        (2 * h);
    EXPECT_LT((bias - fd).norm(), 1e-6 * (1.0 + fd.norm()));
  }
}

TEST_P(CentroidalTest, ComAccelerationBiasIsLinearMomentumRateOverMass) {
  const Model& m = model();
  Data data(m), d(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  computeCentroidalMomentumTimeVariation(m, data, q, v);
  centerOfMass(m, d, q, v);
  EXPECT_LT((data.dAg_v.head<3>() / m.total_mass - d.com_acc_bias).norm(), 1e-10);
}

TEST_P(CentroidalTest, AllTermsAgreeWithSeparateAlgorithms) {
  const Model& m = model();
  Data all(m), d(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  computeAllTerms(m, all, q, v);
  EXPECT_LT((all.M - crba(m, d, q)).norm(), 1e-12 * all.M.norm());
  EXPECT_LT((all.nle - nonLinearEffects(m, d, q, v)).norm(), 1e-12 * all.nle.norm());
  EXPECT_LT((all.Ag - computeCentroidalMap(m, d, q)).norm(), 1e-12 * all.Ag.norm());
  EXPECT_LT((all.Jcom - jacobianCenterOfMass(m, d, q)).norm(), 1e-12);
  centerOfMass(m, d, q, v);
  EXPECT_LT((all.com - d.com).norm(), 1e-12);
  EXPECT_LT((all.com_vel - d.com_vel).norm(), 1e-10);
  EXPECT_LT((all.com_acc_bias - d.com_acc_bias).norm(), 1e-10);
  computeCentroidalMomentumTimeVariation(m, d, q, v);
  EXPECT_LT((all.hg - d.hg).norm(), 1e-10 * (1.0 + d.hg.norm()));
  EXPECT_LT((all.dAg_v - d.dAg_v).norm(), 1e-10 * (1.0 + d.dAg_v.norm()));
  EXPECT_LT((all.J - computeJointJacobians(m, d, q)).norm(), 1e-12);
  updateFramePlacements(m, d);
  for (int f = 0; f < d.nf; ++f)
    EXPECT_LT((all.X_world_frame[f].p - d.X_world_frame[f].p).norm(), 1e-12);
}

}  // namespace
}  // namespace corniche::model::test
