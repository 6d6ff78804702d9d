// integrate / difference on the configuration manifold.
#include "control/model/configuration.hpp"

#include "control/model/kinematics.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

class ConfigurationTest : public RobotTest {};
CORNICHE_ROBOTS(ConfigurationTest);

TEST_P(ConfigurationTest, DifferenceInvertsIntegrate) {
  const Model& m = model();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomQ(), v = randomV(1.5);
    const Eigen::VectorXd q1 = plus(q, v, 1.0);
    EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-14);
    Eigen::VectorXd d(m.nv);
    difference(m, q, q1, d);
    EXPECT_LT((d - v).norm(), 1e-10);
  }
}

TEST_P(ConfigurationTest, IntegrateFollowsTheLocalTwist) {
  // The base moves with constant body twist v: its pose at t is X0 exp(v t), so the world
  // velocity of the base origin at t = 0 is R v_lin.
  const Model& m = model();
  Data d0(m), d1(m);
  const Eigen::VectorXd q = randomQ(), v = randomV();
  const double h = 1e-7;
  forwardKinematics(m, d0, q);
  forwardKinematics(m, d1, plus(q, v, h));
  const Eigen::Vector3d fd = (d1.X_world_body[0].p - d0.X_world_body[0].p) / h;
  EXPECT_LT((fd - d0.X_world_body[0].R * v.head<3>()).norm(), 1e-5);
  const Eigen::AngleAxisd dR(d0.X_world_body[0].R.transpose() * d1.X_world_body[0].R);
  EXPECT_LT((dR.axis() * dR.angle() / h - v.segment<3>(3)).norm(), 1e-5);
}

TEST(Exp6, LogOfExpIsIdentityNearZero) {
  for (double s : {1e-9, 1e-5, 1e-2, 1.0, 3.0}) {
    Vector6d nu;
    nu << 0.3, -0.2, 0.5, 0.1, 0.7, -0.4;
    nu *= s / nu.tail<3>().norm();
    EXPECT_LT((log6(exp6(nu)) - nu).norm(), 1e-12 * (1.0 + nu.norm())) << s;
  }
}

}  // namespace
}  // namespace corniche::model::test
