// The btMultiBody built from the Model places every body where the model's own forward
// kinematics does, and the state round-trips through Bullet's conventions.
#include <gtest/gtest.h>

#include <random>

#include "control/model/configuration.hpp"
#include "control/model/kinematics.hpp"
#include "server/sim/bullet_robot.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

TEST(SimKinematics, BodyPosesMatchModelForwardKinematics) {
  const model::Model& m = testing::mistral().model;
  ShapeStore shapes;
  BulletRobot robot(m, shapes, {});
  model::Data data(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = testing::random_q(m, rng);
    Eigen::VectorXd v(m.nv);
    for (int i = 0; i < m.nv; ++i) v[i] = u(rng);
    robot.set_state(q, v);
    model::forwardKinematics(m, data, q);
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {
      const Eigen::Isometry3d X = robot.body_pose(static_cast<int>(b));
      EXPECT_NEAR((X.translation() - data.X_world_body[b].p).norm(), 0.0, 1e-12) << b;
      EXPECT_NEAR((X.linear() - data.X_world_body[b].R).norm(), 0.0, 1e-12) << b;
    }
    Eigen::VectorXd q2(m.nq), v2(m.nv);
    robot.get_state(q2, v2);
    EXPECT_NEAR((q2.head<3>() - q.head<3>()).norm(), 0.0, 1e-12);
    // quaternions: same rotation up to sign
    EXPECT_NEAR(std::abs(Eigen::Vector4d(q2.segment<4>(3)).dot(q.segment<4>(3))), 1.0, 1e-12);
    EXPECT_NEAR((q2.tail(m.nj) - q.tail(m.nj)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((v2 - v).norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace corniche::sim
